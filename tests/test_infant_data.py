"""Infant data: the shipped statements carry provenance and no numbers; user CSVs are checked."""

import pytest

from tooluse_cli.errors import UserError
from tooluse_cli.study.infant_data import group_curve, load_csv, reference


def test_reference_has_provenance_and_invents_no_numbers():
    ref = reference()
    assert "Rat-Fischer" in ref["provenance"]["cross_section"]
    assert "Fagard" in ref["provenance"]["longitudinal"]
    for s in ref["statement"]:
        assert s["design"] in ("cross-section", "longitudinal") and s["text"]
        assert not any(k in s for k in ("success", "mean", "se"))  # statements, not values


def test_csv_round_trip(tmp_path):
    f = tmp_path / "infants.csv"
    f.write_text(
        "design,age_months,condition,success,se,infant\n"
        "cross-section,18,far,0.3,0.1,\ncross-section,14,far,0.0,,\n"
        "longitudinal,18,far,0.6,,A\n"
    )
    points = load_csv(f)
    assert len(points) == 3 and points[0].se == 0.1 and points[1].se is None
    assert group_curve(points) == {14: 0.0, 18: 0.3}


@pytest.mark.parametrize(
    "body, message",
    [
        ("age,success\n14,0.1\n", "header must be"),
        (
            "design,age_months,condition,success,se,infant\ncross-section,x,far,0.1,,\n",
            "line 2: age_months must be an integer",
        ),
        (
            "design,age_months,condition,success,se,infant\ncross-section,14,far,1.4,,\n",
            "outside \\[0, 1\\]",
        ),
        (
            "design,age_months,condition,success,se,infant\nlongitudinal,14,far,0.1,,\n",
            "need an infant identifier",
        ),
        (
            "design,age_months,condition,success,se,infant\nsideways,14,far,0.1,,\n",
            "design must be one of",
        ),
    ],
)
def test_bad_csv_names_the_problem(tmp_path, body, message):
    f = tmp_path / "bad.csv"
    f.write_text(body)
    with pytest.raises(UserError, match=message):
        load_csv(f)
    with pytest.raises(UserError, match="No such file"):
        load_csv(tmp_path / "missing.csv")
