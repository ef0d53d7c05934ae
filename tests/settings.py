"""Small settings under which the real code paths run fast in tests."""
TINY = ["learning.explore_trials=24", "learning.pibb_samples=2", "learning.pibb_updates=1",
        "learning.extrinsic_updates=1", "learning.affordance_repeats=1", "learning.explore_batch=4",
        "learning.final_candidates=1", "learning.final_repeats=1",
        "learning.refocus_limit=1", "learning.competence_runs=2"]
# The tiny infant the tests share: it finds both S and T within TINY's 24 exploratory actions.
TINY_SEED, TINY_DETECTORS = 4, ["S", "T"]
