"""The built-in hypotheses map ages as the paper describes; H2 infants keep what they had."""

import pytest

from tooluse_cli.config import load_config
from tooluse_cli.errors import ConfigError
from tooluse_cli.plugins import PluginError, hypotheses

EVENTS = ["E", "N", "S", "T", "W"]


@pytest.fixture(scope="module")
def hyp():
    return hypotheses(load_config())


def test_h1_all_skills_planning_grows(hyp):
    h1 = hyp["h1"]
    settings = [h1.at_age(a, 3, EVENTS) for a in (14, 16, 18, 20, 22, 24)]
    assert [s.sequences for s in settings] == [0, 10, 20, 30, 40, 50]
    assert all(s.detectors == tuple(EVENTS) for s in settings)


def test_h2_grows_and_keeps_what_it_had(hyp):
    h2 = hyp["h2"]
    for seed in range(6):
        settings = [h2.at_age(a, seed, EVENTS) for a in (14, 16, 18, 20, 22, 24)]
        sizes = [len(s.detectors) for s in settings]
        assert sizes == [1, 2, 3, 4, 5, 5]  # 3..7 skills with P and R
        for young, old in zip(settings, settings[1:]):
            assert old.detectors[: len(young.detectors)] == young.detectors
        assert all(s.sequences == 50 for s in settings)
    firsts = {h2.at_age(14, seed, EVENTS).detectors for seed in range(20)}
    assert len(firsts) > 1  # infants of one age differ


def test_age_mapping_is_config(hyp):
    cfg = load_config(overrides=["study.h1_sequences=[0, 0, 50, 50, 50, 50]"])
    assert hypotheses(cfg)["h1"].at_age(18, 0, EVENTS).sequences == 50
    with pytest.raises(
        PluginError,
        match="hypothesis 'h1' of plugin 'hypotheses' raised in at_age"
        r"\(\): ValueError: age 15 is not one of the study's ages",
    ):
        hyp["h1"].at_age(15, 0, EVENTS)
    with pytest.raises(ConfigError, match="needs one value per age"):
        load_config(overrides=["study.h2_skills=[3, 7]"])
