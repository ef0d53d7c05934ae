"""Small settings under which the real code paths run fast in tests."""

TINY = [
    "learning.explore.trials=24",
    "learning.search.samples=2",
    "learning.search.updates=1",
    "learning.search.check_every=1",
    "learning.search.check_runs=2",
    "learning.search.discover_updates=1",
    "learning.extrinsic.updates=1",
    "learning.affordance.repeats=1",
    "learning.explore.batch=4",
    "learning.final.candidates=1",
    "learning.final.repeats=1",
    "learning.competence.refocus_limit=1",
    "learning.competence.runs=2",
    # R after a skill: one update, on a tip test loose enough that the tiny infant's ends pass
    # it (a restriction test whose infant never hooks tests nothing).
    "learning.extrinsic.after_updates=1",
    "learning.extrinsic.tip_gap=0.2",
    "learning.extrinsic.tip_span=0.2",
]
# The tiny infant the tests share: it finds both S and T within TINY's 24 exploratory actions.
TINY_SEED, TINY_DETECTORS = 4, ["S", "T"]
