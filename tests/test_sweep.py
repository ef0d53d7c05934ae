"""`tooluse sweep`, end to end on the tiny infant: the table, the figures, a resumed sweep that
keeps its finished points, and bad input."""

import json

import pytest

from tests.settings import TINY, TINY_SEED
from tests.test_cli import tooluse
from tooluse_cli.study.sweep import Point, flips, parse_vary, split_values

SETS = [a for item in TINY for a in ("--set", item)]


def _sweep(tmp_path, *vary):
    args = [
        "sweep",
        "routes",
        *[a for v in vary for a in ("--vary", v)],
        "--infants",
        "1",
        "--first-seed",
        str(TINY_SEED),
        "--runs",
        "2",
        "--workers",
        "1",
        "--store",
        str(tmp_path / "store"),
        "--out",
        str(tmp_path / "out"),
        *SETS,
    ]
    return tooluse(*args)


def test_values_split_at_top_level_commas_only():
    assert split_values('0.5,[0.1, 0.2],"a,b"') == ["0.5", "[0.1, 0.2]", '"a,b"']
    assert parse_vary("scene.toy_shift=[0,-0.02],[0,0.02]") == (
        "scene.toy_shift",
        ["[0,-0.02]", "[0,0.02]"],
    )


def test_a_claim_flips_where_its_threshold_is_not_met():
    rows = [
        {"label": Point((("k", "1"),), 0).label, "claims": {"a": True, "b": True}},
        {"label": Point((("k", "2"),), 0).label, "claims": {"a": False, "b": True}},
    ]
    assert flips(rows) == {"a": ["k=2, first_seed=0"]}


@pytest.mark.sim
def test_a_tiny_sweep_runs_resumes_and_reports(tmp_path):
    """A judgement-only key (the pair threshold): both points share the stored infant; the first
    point, finished in an earlier run, is kept, not recomputed."""
    first = _sweep(tmp_path, "claims.route_pair_min=0.2")
    assert first.returncode == 0, first.stderr
    (kept,) = (tmp_path / "out" / "points").glob("*.json")
    before = kept.read_text()
    both = _sweep(tmp_path, "claims.route_pair_min=0.2,1.0")
    assert both.returncode == 0, both.stderr
    assert kept.read_text() == before  # kept as it was
    summary = json.loads((tmp_path / "out" / "sweep.json").read_text())
    assert [p["settings"] for p in summary["points"]] == [
        {"claims.route_pair_min": "0.2"},
        {"claims.route_pair_min": "1.0"},
    ]
    a, b = summary["points"]
    assert a["per_seed"] == b["per_seed"]  # one infant, one measurement
    assert a["provenance"]["config"]["claims"]["route_pair_min"] == 0.2
    best = a["per_seed"][str(TINY_SEED)]["best_hook_then_R"]
    assert a["claims"]["hook_then_R_ge"] == (best >= 0.2) and b["claims"]["hook_then_R_ge"] == (
        best >= 1.0
    )
    assert ("hook_then_R_ge" in summary["flips"]) == (0.2 <= best < 1.0)
    table = (tmp_path / "out" / "sweep.md").read_text()
    assert "| claims.route_pair_min |" in table
    assert "\n| 0.2 | " in table and "\n| 1.0 | " in table
    assert (tmp_path / "out" / "sweep_claims_route_pair_min.png").stat().st_size > 1000
    assert "Sweep: routes" in both.stdout


@pytest.mark.sim
def test_bad_vary_is_one_error_line_before_any_work(tmp_path):
    for vary, says in (
        ("learning.no_such_key=1,2", "unknown key `learning.no_such_key`"),
        ("learning.pibb.h=1,,2", "an empty value"),
        ("learning.pibb.h=nan,2", "learning.pibb.h"),
        ("novalue", "expected KEY=V1,V2"),
        ("learning.pibb.h=2,2", "a value given twice"),
    ):
        out = _sweep(tmp_path, vary)
        assert out.returncode == 2, (vary, out.stderr)
        lines = out.stderr.strip().splitlines()
        assert len(lines) == 1 and lines[0].startswith("error:") and says in lines[0], (vary, lines)
    assert not (tmp_path / "store").exists()
    out = tooluse(
        "sweep", "bogus", "--store", str(tmp_path / "store"), "--out", str(tmp_path / "o")
    )
    assert out.returncode == 2 and "unknown measure 'bogus'" in out.stderr
