"""The shipped paper infants (study/shipped.py): current, complete, and used only under their
exact key. (That a shipped infant equals a fresh learn of it, bit for bit, takes a paper
infant's free play: `.ci/run` checks seed 0 with `tooluse explore` and `tooluse verify`.)"""

import pytest

from tooluse_cli import events
from tooluse_cli.config import load_config
from tooluse_cli.mind.library import SkillLibrary
from tooluse_cli.plugins import resolve_detectors
from tooluse_cli.store import RunStore, library_key
from tooluse_cli.study import shipped
from tooluse_cli.study.runner import known_libraries


def test_the_shipped_infants_are_learned_at_todays_defaults():
    """Fails once a change alters the key of what free play learns (its settings, the library
    schema, the version): then `tooluse store ship` re-makes the set, so that no study takes a
    stale infant (it would not anyway: the keys no longer match, and it learns them)."""
    cfg = load_config(shipped.PROFILE)
    names = sorted(resolve_detectors(cfg, None))
    infants = shipped.manifest()["infants"]
    assert sorted(map(int, infants)) == list(shipped.SEEDS), "no shipped set: tooluse store ship"
    for seed, entry in infants.items():
        assert entry["key"] == library_key(cfg, int(seed), names), (
            f"shipped infant {seed} was learned under other settings: run `tooluse store ship`"
        )
        library = SkillLibrary.load(shipped.ROOT / entry["key"])
        assert library.seed == int(seed) and library.detectors == names == entry["detectors"]
        assert {"P", "R"} <= set(library.skills)


@pytest.mark.sim
def test_a_study_takes_a_shipped_infant_only_under_its_exact_key(
    tmp_path, monkeypatch, tiny_cfg, tiny_library
):
    from tests.settings import TINY, TINY_DETECTORS, TINY_SEED
    from tooluse_cli.progress import MIN_AN_INFANT, shipped_line

    monkeypatch.setattr(shipped, "ROOT", tmp_path / "shipped")
    key = library_key(tiny_cfg, TINY_SEED, TINY_DETECTORS)
    shipped.ship({TINY_SEED: (key, tiny_library)}, {})
    store, seen = RunStore(tmp_path / "store"), []
    got = known_libraries(store, {TINY_SEED: key}, True, seen.append)[TINY_SEED]
    assert got.fingerprint() == tiny_library.fingerprint()
    assert seen == [events.ShippedLibraries((TINY_SEED,), ())]
    line = shipped_line((4,), ())
    assert "1 infant (seed 4) from the shipped libraries; `--relearn` learns them afresh" in line
    assert f"(about {MIN_AN_INFANT} min on 2 cores)" in line
    assert f"(about {2 * MIN_AN_INFANT} min on 2 cores)" in shipped_line((4, 5), ())
    # --relearn: not taken; another setting's key: not taken, and said so
    assert known_libraries(store, {TINY_SEED: key}, False, seen.append)[TINY_SEED] is None
    other = load_config(overrides=TINY + ["learning.search.decay=0.8"])
    seen.clear()
    changed = library_key(other, TINY_SEED, TINY_DETECTORS)
    assert known_libraries(store, {TINY_SEED: changed}, True, seen.append)[TINY_SEED] is None
    assert seen == [events.ShippedLibraries((), (TINY_SEED,))]
    assert "learned under other settings: learning them here" in shipped_line((), (4,))
    # the store's own copy comes first, and a shipped one is never written into the store
    assert store.get_library(key) is None


def test_the_progress_estimate_of_an_infant_s_free_play_is_near_what_the_shipped_ones_took():
    """The time left a study shows weighs an unfinished infant by `runner.free_play_trials`:
    at the defaults it is within a quarter of the mean trials the shipped infants took
    (a learner whose budget changed without the estimate fails here)."""
    import numpy as np

    from tooluse_cli.study.runner import free_play_trials

    cfg = load_config(shipped.PROFILE)
    entries = shipped.manifest()["infants"].values()
    took = np.mean([SkillLibrary.load(shipped.ROOT / e["key"]).trials for e in entries])
    estimate = free_play_trials(cfg, len(resolve_detectors(cfg, None)))
    assert abs(estimate - took) <= 0.25 * took, (estimate, took)
