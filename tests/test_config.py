"""The typed config: profiles, files, --set overrides and the one-line errors."""

import pytest

from tooluse_cli.config import load_config, parse_override, profiles
from tooluse_cli.errors import ConfigError


def test_defaults_validate_and_profiles_exist():
    cfg = load_config()
    assert set(cfg.conditions) == {"close", "far_near_above", "far_above", "far_side"}
    assert {"quick", "paper"} <= set(profiles())
    for name in profiles():
        load_config(name)


def test_the_defaults_are_the_paper_profile_and_quick_only_shrinks_budgets():
    """`paper` names the defaults (broken: a profile that sets a value the defaults do not
    have); `quick` differs from them only in budgets, every key it sets in the schema."""
    assert load_config("paper").model_dump() == load_config().model_dump()
    assert profiles()["paper"] == {}
    quick, full = load_config("quick").model_dump(), load_config().model_dump()

    def changed(a, b, at=""):
        if isinstance(a, dict):
            return [k for key in a for k in changed(a[key], b[key], f"{at}{key}.")]
        return [at[:-1]] if a != b else []

    budgets = {"trials", "samples", "updates", "after_updates", "check_runs", "discover_updates"}
    budgets |= {"check_patience", "stale", "single_condition_repeats", "runs", "repeats"}
    budgets |= {"infants"}
    moved = changed(quick, full)
    assert moved and all(key.rsplit(".", 1)[-1] in budgets for key in moved), moved


def test_precedence_profile_file_then_set(tmp_path):
    f = tmp_path / "c.toml"
    f.write_text("[lab]\ntests = 7\n[physics]\ntime_step = 0.002\n")
    cfg = load_config("paper", f, ["physics.time_step=0.001"])
    assert cfg.lab.tests == 7 and cfg.physics.time_step == 0.001
    assert (
        cfg.learning.search.samples == load_config("paper").learning.search.samples
    )  # the profile's


def test_a_partial_nested_table_keeps_its_other_fields():
    cfg = load_config(overrides=["perception.toy.saturation_min=130"])
    assert cfg.perception.toy.saturation_min == 130 and cfg.perception.toy.hue == (170, 8)


def test_the_resolved_config_is_the_same_whichever_way_defaults_are_reached():
    # Merging onto the schema's defaults must not change what an empty config resolves to
    # (the run store's keys depend on it).
    from tooluse_cli.config import Config

    assert load_config().model_dump() == Config().model_dump()


def test_override_values_are_toml_typed():
    assert parse_override("a.b=3") == (["a", "b"], 3)
    assert parse_override("a=[1, 2]") == (["a"], [1, 2])
    assert parse_override("a=lagged") == (["a"], "lagged")


def test_partial_condition_refines_defaults():
    cfg = load_config(overrides=["conditions.close.toy_xy=[0.56, -0.28]"])
    assert cfg.conditions["close"].toy_xy == (0.56, -0.28)
    assert len(cfg.conditions["close"].posture_deg) == 7


@pytest.mark.parametrize(
    "override, message",
    [
        ("physics.time_stepp=1", r"unknown key `physics.time_stepp` \(allowed: .*time_step"),
        ("physics.time_step=-1", r"`physics.time_step`: Input should be greater than 0 \(got -1\)"),
        (
            "physics.contact_model=soft",
            r"`physics.contact_model`: Input should be 'point' or 'hydroelastic'",
        ),
        (
            "conditions.close.posture_deg=[10, 30, 0, 40, 0, 0, 0]",
            r"J1 = 10.0 deg is outside Table I",
        ),
        ("nonsense", r"expected key=value"),
        (
            "physics.kd=[-5, 6, 3, 2, 0.6, 0.6, 0.6]",
            r"`physics.kd.0`: Input should be greater than or equal to 0",
        ),
        (
            "learning.search.check_every=0",
            r"`learning.search.check_every`: Input should be greater than or equal to 1",
        ),
        # no silent coercion
        (
            "learning.search.samples=true",
            r"`learning.search.samples`: expected a number \(got True\)",
        ),
        (
            "learning.search.samples='4'",
            r"`learning.search.samples`: expected a number \(got '4'\)",
        ),
        (
            "learning.practice.noise='yes'",
            r"`learning.practice.noise`: expected true or false \(got 'yes'\)",
        ),
        (
            "learning.practice.noise=1",
            r"`learning.practice.noise`: expected true or false \(got 1\)",
        ),
        ("study.ages=[14, true]", r"`study.ages`: expected a number"),
        # settings that cannot be right
        (
            "conditions.far_side.toy_xy=[3.0, -0.26]",
            r"`conditions.far_side.toy_xy` \(3, -0.26\) puts the toy off the table",
        ),
        ("scene.toy_shift=[0, 0.8]", r"with scene.toy_shift puts the toy off the table"),
        ("camera.eye=[0.5, -0.29, 0.0]", r"`camera.eye` sits on the point it looks at"),
        (
            "camera.overview_eye=[0.3, -0.25, 0.9]",
            r"`camera.overview_eye` looks straight up or down",
        ),
        ("lab.beta_q=8\nlab.alpha=1", r"holds a line break"),
        (
            "learning.search.incumbent=false",
            r"`learning.search.incumbent` was retired with the variants it switched: today's "
            r"model is the one the paper profile ran \(CHANGELOG.md, the model is the defaults\)",
        ),
        ("learning.retrieve.moved_per_update=2", r"`learning.retrieve` was retired"),
        ("learning.pibb.weighting='rank'", r"`learning.pibb.weighting` was retired"),
    ],
)
def test_bad_values_name_the_key(override, message):
    with pytest.raises(ConfigError, match=message):
        load_config(overrides=[override])


def test_bad_files_and_profiles(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("seed = = 1\n")
    with pytest.raises(ConfigError, match="not valid TOML"):
        load_config(config_file=bad)
    with pytest.raises(ConfigError, match="No such file"):
        load_config(config_file=tmp_path / "missing.toml")
    with pytest.raises(ConfigError, match=r"unknown profile 'fast' \(known: paper, quick\)"):
        load_config("fast")
