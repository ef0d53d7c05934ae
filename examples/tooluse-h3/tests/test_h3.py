"""The `h3` plugin, installed (`pip install -e examples/tooluse-h3`) and found through its real
entry point: planning and events both grow with age, and an older infant keeps what it had."""

from tooluse_cli.config import load_config
from tooluse_cli.plugins import hypotheses, lab_strategies
from tooluse_cli.study.designs import parse_designs

EVENTS = ("N", "E", "W", "S", "T")


def test_h3_is_found_beside_h1_and_h2_and_compare_takes_it():
    cfg = load_config(overrides=['study.designs=["h1:planning", "h3:planning"]'])
    found = hypotheses(cfg)
    assert {"h1", "h2", "h3"} <= set(found) and vars(found["h3"])["_plugin"] == "h3"
    designs = parse_designs(cfg.study.designs, found, lab_strategies(cfg))
    assert [d.hypothesis for d in designs] == ["h1", "h3"]


def test_h3_grows_planning_and_events_and_keeps_what_a_younger_infant_had():
    """Per infant, from one age to the next: the events include every younger age's (broken: an
    age that drops an event), the sequences never fall, both grow over the study, and each is
    what H2 and H1 give at that age."""
    cfg = load_config()
    found = hypotheses(cfg)
    h1, h2, h3 = found["h1"], found["h2"], found["h3"]
    ages = list(cfg.study.ages)
    for seed in range(20):
        at = [h3.at_age(a, seed, EVENTS) for a in ages]
        for a, s in zip(ages, at):
            assert s.detectors == h2.at_age(a, seed, EVENTS).detectors
            assert s.sequences == h1.at_age(a, seed, EVENTS).sequences
        for younger, older in zip(at, at[1:]):
            assert set(younger.detectors) <= set(older.detectors), (seed, younger, older)
            assert younger.sequences <= older.sequences
        assert len(at[0].detectors) < len(at[-1].detectors)
        assert at[0].sequences < at[-1].sequences
