"""PI^BB as its authors run it (docs/model.md, Motor skills): the incumbent, the budget a
primitive needs, discovery, and the sigma sized at the blade. The loop's tests are numpy only;
the last runs the tiny infant's free play."""

from types import SimpleNamespace

import numpy as np
import pytest

from tests.settings import TINY, TINY_DETECTORS, TINY_SEED
from tooluse_cli.config import load_config
from tooluse_cli.motor.optimisers import PibbFactory
from tooluse_cli.phases.free_play.search import Checks, Discovery, search_skill

D = 12


def _search(evaluate, start, cfg_overrides=(), **kw):
    cfg = load_config(overrides=list(cfg_overrides))
    factory = PibbFactory()
    return search_skill(
        lambda x0, s: factory.create(x0, s, np.random.default_rng(7), 6, cfg),
        evaluate,
        [start],
        ["close"],
        sigma=np.full(D, kw.pop("sigma", 0.5)),
        updates=kw.pop("updates", 6),
        candidates=1,
        repeats=2,
        **kw,
    )


def _noisy_bowl(seed: int, best: np.ndarray, finals: list, unlucky_start: float = 0.0):
    """A cost with its minimum at `best`, every call's thetas meeting one noise draw (common
    noise), the start choice's draw `unlucky_start` off in every parameter; the final choice's
    calls are recorded (thetas, costs)."""
    rng, calls = np.random.default_rng(seed), []

    def evaluate(thetas, conditions, part):
        thetas = np.atleast_2d(thetas)
        shift = rng.normal(0.0, 0.05, D) + (0 if calls else unlucky_start)  # one draw a call
        calls.append(part)
        costs = np.sum((thetas + shift - best) ** 2, axis=1)
        if part == "final":
            finals.append((thetas.copy(), costs))
        return costs

    return evaluate


@pytest.mark.parametrize("seed", range(6))
def test_the_kept_primitive_is_never_worse_than_its_start_on_the_same_draws(seed):
    """With the incumbent the start is a final candidate: whatever the samples did, the skill
    kept costs at most what its start costs on the final choice's fresh runs, which every
    candidate meets alike. On a start at the optimum whose one run was unlucky, with a sigma far
    wider than the bowl, the loop without the incumbent keeps something worse."""
    best = np.zeros(D)
    for incumbent in (True, False):
        finals = []
        kept, _ = _search(
            _noisy_bowl(seed, best, finals, unlucky_start=0.5),
            best.copy(),
            ["learning.search.incumbent=true"] if incumbent else [],
            incumbent=incumbent,
        )
        thetas = finals[0][0]
        mean_costs = np.mean([costs for _, costs in finals], axis=0)
        k = int(np.flatnonzero(np.all(thetas == kept, axis=1))[0])
        start = [i for i, th in enumerate(thetas) if np.array_equal(th, best)]
        if incumbent:
            assert start and mean_costs[k] <= mean_costs[start[0]]
        else:
            assert not start and np.sum(kept**2) > 0


def test_the_mean_is_the_first_sample_of_every_update_with_the_incumbent():
    """dmpbbo's first_is_mean: each update runs the optimiser's mean beside its samples."""
    asked = []
    finals = []
    bowl = _noisy_bowl(0, np.ones(D), finals)

    def evaluate(thetas, conditions, part):
        if part == "search":
            asked.append(np.atleast_2d(thetas).copy())
        return bowl(thetas, conditions, part)

    _search(evaluate, np.zeros(D), ["learning.search.incumbent=true"], incumbent=True, updates=4)
    updates = asked[1:]  # the first call is the start choice
    assert len(updates) == 4
    np.testing.assert_array_equal(updates[0][0], np.zeros(D))  # the mean at the start
    for earlier, later in zip(updates, updates[1:]):
        assert not np.array_equal(later[0], earlier[0])  # the mean moved with the update
        assert not any(np.array_equal(later[0], th) for th in later[1:])


def test_a_primitive_stops_at_its_budget_and_once_its_check_passes():
    """With checks every two updates: a primitive whose check never passes spends its whole
    budget (the `updates` given), one whose check passes at update 4 stops there; one whose
    event has not fired for `stale` updates stops then."""
    calls = []

    def evaluate(thetas, conditions, part):
        calls.append(part)
        return np.sum(np.atleast_2d(thetas) ** 2, axis=1)

    never = Checks(2, lambda theta: 0.0, 0.8)
    _, trace = _search(evaluate, np.ones(D), checks=never, updates=9)
    assert calls.count("search") == 1 + 9 and trace.stopped == "updates"
    assert [u for u, _ in trace.checks] == [0, 2, 4, 6, 8]

    calls.clear()
    shares = iter([0.1, 0.5, 0.9, 0.0])  # the start, then updates 2 and 4
    _, trace = _search(evaluate, np.ones(D), checks=Checks(2, lambda th: next(shares), 0.8))
    assert calls.count("search") == 1 + 4 and trace.stopped == "competent"

    calls.clear()
    fired = [np.array([1.0])]  # the start produced the event; no sample does after it

    def quiet(thetas, conditions, part):
        fired[0] = np.zeros(len(np.atleast_2d(thetas))) if part == "search" and calls else fired[0]
        return evaluate(thetas, conditions, part)

    _, trace = _search(quiet, np.ones(D), fired=lambda: fired[0], stale=3, updates=20)
    assert calls.count("search") == 1 + 3 and trace.stopped == "stale" and trace.discovered == 0


def test_a_passing_check_is_confirmed_on_fresh_runs_before_the_search_stops():
    """With `confirm`, a check that reaches the threshold counts the mean of its two blocks of
    runs: a lucky first block (0.9) that the second does not bear out (0.5) does not stop the
    search; one it bears out does. Without it the first block alone stops it."""

    def evaluate(thetas, conditions, part):
        return np.sum(np.atleast_2d(thetas) ** 2, axis=1)

    lucky = Checks(2, lambda theta: 0.9, 0.8)
    _, trace = _search(evaluate, np.ones(D), checks=lucky, updates=6)
    assert trace.stopped == "competent" and trace.checks == [(0, 0.9)]
    unconfirmed = Checks(2, lambda theta: 0.9, 0.8, confirm=lambda theta: 0.5)
    _, trace = _search(evaluate, np.ones(D), checks=unconfirmed, updates=6)
    assert trace.stopped == "updates" and [s for _, s in trace.checks] == pytest.approx([0.7] * 4)
    borne_out = Checks(2, lambda theta: 0.9, 0.8, confirm=lambda theta: 0.8)
    _, trace = _search(evaluate, np.ones(D), checks=borne_out, updates=6)
    assert trace.stopped == "competent" and trace.checks == [(0, pytest.approx(0.85))]


def test_discovery_searches_wide_until_a_sample_produces_the_event_then_refines_it():
    """A start that has not produced the event: the wide search runs until one of its samples
    does (here the first within 0.6 of a far target), and the refinement starts from that
    sample; with no hit in its budget, from the start."""
    target = np.full(D, 1.0)
    last = {}

    def evaluate(thetas, conditions, part):
        thetas = np.atleast_2d(thetas)
        last["hits"] = (np.linalg.norm(thetas - target, axis=1) < 1.6).astype(float)
        last.setdefault("parts", []).append((part, thetas.copy()))
        return np.sum((thetas - target) ** 2, axis=1)

    wide = Discovery(updates=30, sigma=np.full(D, 0.6))
    _, trace = _search(
        evaluate,
        np.zeros(D),
        fired=lambda: last["hits"],
        discovery=wide,
        sigma=0.01,
        updates=2,
    )
    assert trace.discovered is not None and trace.discovered >= 1
    discover = [th for part, th in last["parts"] if part == "discover"]
    near = np.linalg.norm(discover[-1] - target, axis=1)
    found = discover[-1][np.argmin(np.where(near < 1.6, near, np.inf))]  # the cheapest hit
    refine = [th for part, th in last["parts"] if part == "search"][1]
    assert np.linalg.norm(refine - found, axis=1).max() < 0.1  # narrow sigma about the find

    last.clear()
    none = Discovery(updates=2, sigma=np.full(D, 1e-6))
    _, trace = _search(
        evaluate, np.zeros(D), fired=lambda: last["hits"], discovery=none, sigma=0.01, updates=1
    )
    assert trace.discovered is None


def test_discovery_searches_with_its_own_optimiser_and_refinement_with_the_search_s():
    """`Discovery.make_optimiser` (discovery weighted apart, `learning.pibb.discover_weighting`):
    discovery's asks come from it, refinement's from the search's; the config helper gives
    discovery the weighting named and leaves everything else as it was."""
    from tooluse_cli.phases.free_play.learn import discover_config

    made, parts = [], []

    def evaluate(thetas, conditions, part):
        parts.append(part)
        return np.sum((np.atleast_2d(thetas) - 1.0) ** 2, axis=1)

    cfg = load_config(
        overrides=["learning.pibb.weighting=rank", "learning.pibb.discover_weighting=exp"]
    )
    factory = PibbFactory()

    def making(tag, config):
        def make(x0, s):
            made.append((tag, len(parts)))
            return factory.create(x0, s, np.random.default_rng(7), 6, config)

        return make

    found = iter([0.0] * 3 + [1.0] + [1.0] * 50)  # discovery's third update finds the event
    hits = lambda: np.full(6, next(found))  # noqa: E731
    wide = Discovery(updates=5, sigma=np.full(D, 0.5), make_optimiser=making("discover", cfg))
    search_skill(
        making("refine", cfg),
        evaluate,
        [np.zeros(D)],
        ["close"],
        sigma=np.full(D, 0.01),
        updates=2,
        candidates=1,
        repeats=2,
        fired=hits,
        discovery=wide,
    )
    assert [tag for tag, _ in made] == ["discover", "refine"]
    assert "discover" not in parts[made[1][1] :]  # refinement's optimiser made after discovery
    assert discover_config(cfg).learning.pibb.weighting == "exp"
    assert discover_config(cfg).learning.search == cfg.learning.search
    assert discover_config(load_config()) == load_config()


def test_without_refine_unfound_a_discovery_that_found_nothing_ends_the_search():
    """A discovery that found nothing in its budget: with `refine_unfound` the narrow search
    then refines the start for its updates; without, the search stops there, keeping the start."""
    calls = []

    def evaluate(thetas, conditions, part):
        calls.append(part)
        return np.sum(np.atleast_2d(thetas) ** 2, axis=1)

    never = lambda: np.zeros(6)  # noqa: E731 - nothing ever produces the event
    for refine in (True, False):
        calls.clear()
        blind = Discovery(updates=3, sigma=np.full(D, 0.5), refine_unfound=refine)
        theta, trace = _search(
            evaluate, np.ones(D), fired=never, discovery=blind, sigma=0.01, updates=5
        )
        assert calls.count("discover") == 3 and trace.discovered is None
        if refine:
            assert calls.count("search") == 1 + 5 and trace.stopped == "updates"
        else:
            assert calls.count("search") == 1 and trace.stopped == "undiscovered"


def test_with_check_patience_a_refinement_stops_once_its_mean_stops_climbing():
    """Checks every two updates, patience 3: a mean checked at 0.3 from the start on stops after
    three checks that do not beat it (update 6); one that keeps climbing, below the threshold,
    spends its whole budget; no patience, the whole budget."""
    calls = []

    def evaluate(thetas, conditions, part):
        calls.append(part)
        return np.sum(np.atleast_2d(thetas) ** 2, axis=1)

    flat = Checks(2, lambda theta: 0.3, 0.8, patience=3)
    _, trace = _search(evaluate, np.ones(D), checks=flat, updates=12)
    assert calls.count("search") == 1 + 6 and trace.stopped == "flat"
    assert [u for u, _ in trace.checks] == [0, 2, 4, 6]

    calls.clear()
    climbing = iter(np.linspace(0.0, 0.7, 7))
    _, trace = _search(
        evaluate,
        np.ones(D),
        checks=Checks(2, lambda th: next(climbing), 0.8, patience=3),
        updates=12,
    )
    assert calls.count("search") == 1 + 12 and trace.stopped == "updates"

    calls.clear()
    _, trace = _search(evaluate, np.ones(D), checks=Checks(2, lambda theta: 0.3, 0.8), updates=12)
    assert calls.count("search") == 1 + 12 and trace.stopped == "updates"


def test_discovery_first_tries_its_demonstrations_and_refines_one_that_produces_the_event():
    """Discovery's first step, the demonstrations: the cheapest that produces the event is
    refined with no wide search; when none does, the wide search runs from the start."""
    target = np.full(D, 1.0)
    last = {}

    def evaluate(thetas, conditions, part):
        thetas = np.atleast_2d(thetas)
        last["hits"] = (np.linalg.norm(thetas - target, axis=1) < 0.5).astype(float)
        last.setdefault("parts", []).append(part)
        last.setdefault("thetas", []).append((part, thetas.copy()))
        return np.sum((thetas - target) ** 2, axis=1)

    near, nearer, off = np.full(D, 0.9), np.full(D, 0.95), np.full(D, -1.0)
    for demos, found in (((off, near, nearer), nearer), ((off,), None)):
        last.clear()
        shown = Discovery(updates=4, sigma=np.full(D, 1e-6), demos=demos)
        _, trace = _search(
            evaluate, np.zeros(D), fired=lambda: last["hits"], discovery=shown, sigma=0.01
        )
        if found is not None:
            assert last["parts"].count("discover") == 1 and trace.demonstrated
            assert trace.discovered == 0
            refine = [th for part, th in last["thetas"] if part == "search"][1]
            assert np.abs(refine - found).max() < 0.1  # the narrow search about the demo
        else:
            assert last["parts"].count("discover") == 1 + 4 and not trace.demonstrated
            assert trace.discovered is None


def test_sigma_at_the_blade_scales_to_the_centimetres_asked():
    """The refinement's sigma moves the blade the asked rms at a condition's posture, from the
    kinematics; today's search sigma moves it about ten times the motor noise's."""
    from tooluse_cli.bodies.state import condition_state
    from tooluse_cli.motor.blade import blade_rms, scale_at_blade
    from tooluse_cli.phases.rollouts import dmp_of, param_sigma

    cfg = load_config(profile="paper")
    L, dmp = cfg.learning, dmp_of(cfg)
    posture = condition_state(cfg, "far_side").posture
    theta = np.r_[np.zeros(70), posture]
    sigma = param_sigma(L, L.search.weight_sigma, L.search.goal_sigma)
    scale, rms = scale_at_blade(dmp, theta, posture, sigma, 0.015, np.random.default_rng(0))
    assert rms == pytest.approx(0.015, rel=0.05) and 0 < scale < 1
    rng = np.random.default_rng(1)
    wide = blade_rms(dmp, theta, posture, rng.standard_normal((32, 77)) * sigma)
    noise = param_sigma(L, L.motor_noise.weight, L.motor_noise.goal)
    motor = blade_rms(dmp, theta, posture, rng.standard_normal((32, 77)) * noise)
    assert wide > 5 * motor > 0.002


def test_a_demonstration_reaches_the_primitive_from_another_posture():
    """The DMP fitted to "to that posture, then its primitive" from another posture ends where
    the primitive ends (within 1 cm of blade), starting from the new posture."""
    from tooluse_cli.bodies.state import condition_state
    from tooluse_cli.motor.blade import blade_path, demonstration
    from tooluse_cli.phases.rollouts import dmp_of

    cfg = load_config(profile="paper")
    dmp, rng = dmp_of(cfg), np.random.default_rng(2)
    here = condition_state(cfg, "far_side").posture
    there = condition_state(cfg, "close").posture
    theta = np.r_[rng.normal(0, 0.3, 70), there + rng.normal(0, 0.05, 7)]
    shown = demonstration(dmp, here, there, theta)
    np.testing.assert_allclose(dmp.rollout(shown, here)[:, 0], here)
    end = blade_path(dmp, shown, here)[0, -1] - blade_path(dmp, theta, there)[0, -1]
    assert np.linalg.norm(end) < 0.01


@pytest.mark.sim
def test_discovery_runs_only_its_own_condition():
    """In free play with discovery on, every discovery run of a primitive is from that
    primitive's own condition, and a primitive whose start's runs produced the event does not
    discover."""
    from tooluse_cli.executors import LocalExecutor
    from tooluse_cli.phases.free_play import Exploration, FreePlay
    from tooluse_cli.plugins import resolve_detectors
    from tooluse_cli.report import trials_by_kind

    new = [
        "learning.search.incumbent=true",
        "learning.search.blade_cm=1.5",
        "learning.search.discover_updates=2",
        "learning.search.check_every=1",
        "learning.search.check_runs=2",
        "learning.search.updates=2",
    ]
    cfg = load_config(overrides=TINY + new)
    runs = []
    with LocalExecutor(cfg, 2) as ex:
        play = FreePlay(cfg, TINY_SEED, resolve_detectors(cfg, TINY_DETECTORS), ex)
        real = play.evaluate

        explored = Exploration(play)

        def watched(task, thetas, conditions, rng, part="search", *args, **kw):
            # which of the skill's searches this is: the ones before it have been recorded
            runs.append((task.name, part, list(conditions), len(play.searches.get(task.name, []))))
            return real(task, thetas, conditions, rng, part, *args, **kw)

        play.evaluate = watched
        explored.run()
    discovering = [(n, c, i) for n, part, c, i in runs if part == "discover"]
    assert discovering, "the tiny infant's far primitives discover"
    for name, conds, i in discovering:
        search = play.searches[name][i]
        assert set(conds) == {search["primitive"]}  # its own condition, alone
        assert search["discovered"] != 0  # only where the start's own runs had not produced it
    for s in play.searches["S"] + play.searches["T"]:  # the curve of the mean, against trials
        spent = [t for t, _ in s["mean_curve"]]
        assert spent and spent == sorted(spent) and all(0 <= v <= 1 for _, v in s["mean_curve"])
    # the kinds the explore command prints cover discovery's and the checks' trials too
    by_kind = trials_by_kind(SimpleNamespace(trials_by_part=play.spent))
    assert by_kind["their discovery"] > 0 and by_kind["their checks of the mean"] > 0
    assert sum(by_kind.values()) == play.trials


def test_with_checks_the_kept_primitive_is_the_best_checked_never_worse_than_its_start():
    """With checks (all on the same draws), the skill kept is the checked theta with the highest
    share: a search whose mean only got worse keeps its start, whatever the costs say."""
    start = np.full(D, 3.0)
    shares = iter([0.5, 0.3, 0.1, 0.0])  # the start, then updates 2, 4, 6

    def evaluate(thetas, conditions, part):
        return np.sum(np.atleast_2d(thetas) ** 2, axis=1)  # the cost falls towards 0

    kept, trace = _search(evaluate, start, checks=Checks(2, lambda th: next(shares), 0.8))
    np.testing.assert_array_equal(kept, start)
    assert [s for _, s in trace.checks] == [0.5, 0.3, 0.1, 0.0]


@pytest.mark.sim
def test_per_posture_a_focus_searches_the_primitive_of_the_posture_that_produced_the_event():
    """With `learning.focus.per_posture`, an event produced from c makes the infant search c's
    primitive alone, from c's runs, while c's is unsettled: each focus of exploration (a
    competence entry of the log) is the search of its trial's condition; each primitive is
    searched at most 1 + refocus_limit times; after exploration every posture has one."""
    from tooluse_cli.executors import LocalExecutor
    from tooluse_cli.phases.free_play import Exploration, FreePlay
    from tooluse_cli.plugins import resolve_detectors

    cfg = load_config(overrides=TINY + ["learning.focus.per_posture=true"])
    practised = []
    with LocalExecutor(cfg, 2) as ex:
        play = FreePlay(cfg, TINY_SEED, resolve_detectors(cfg, TINY_DETECTORS), ex)
        real = play.evaluate

        def watched(task, thetas, conditions, rng, part="search", *args, **kw):
            if part == "search":
                practised.append((task.name, len(play.searches.get(task.name, [])), conditions))
            return real(task, thetas, conditions, rng, part, *args, **kw)

        play.evaluate = watched
        explored = Exploration(play).run()
    for name in TINY_DETECTORS:
        searches = play.searches[name]
        focused = [e["condition"] for e in explored.log if name in e.get("competence", {})]
        assert focused, f"the tiny infant focuses on {name} during exploration"
        assert [s["primitive"] for s in searches[: len(focused)]] == focused
        for _, i, conditions in (p for p in practised if p[0] == name):
            assert set(conditions) == {searches[i]["primitive"]}  # its own posture alone
        per = [s["primitive"] for s in searches]
        assert all(per.count(c) <= 1 + cfg.learning.competence.refocus_limit for c in per)
        assert set(per) == set(play.states)
        assert len(explored.learned[name][0].thetas) == len(play.states)


@pytest.mark.sim
@pytest.mark.parametrize("foreign,demo", [(False, False), (True, False), (False, True)])
def test_per_posture_a_primitive_starts_from_its_posture_s_actions_and_with_foreign_the_rest(
    foreign, demo
):
    """A focus of c's primitive at an occurrence from c weighs, as starts, the primitive kept
    for c (a refocus), the actions that produced the event from c so far and, with
    `learning.focus.foreign_starts`, those that produced it elsewhere; with
    `learning.search.discover_demo`, a search whose start did not produce the event first
    weighs a demonstration of each primitive kept elsewhere whose check produced it."""
    from tooluse_cli.executors import LocalExecutor
    from tooluse_cli.phases.free_play import Exploration, FreePlay
    from tooluse_cli.plugins import resolve_detectors

    sets = [
        "learning.focus.per_posture=true",
        f"learning.focus.foreign_starts={str(foreign).lower()}",
        f"learning.search.discover_demo={str(demo).lower()}",
        "learning.search.discover_updates=1",
    ]
    cfg = load_config(overrides=TINY + sets)
    weighed = {}  # (skill, search) -> the starts weighed, the first evaluation of its search
    discovering = {}  # (skill, search) -> the thetas of its discovery's first evaluation
    shown = {}  # (skill, search) -> the conditions whose primitives were demonstrated
    with LocalExecutor(cfg, 2) as ex:
        play = FreePlay(cfg, TINY_SEED, resolve_detectors(cfg, TINY_DETECTORS), ex)
        real = play.evaluate

        def watched(task, thetas, conditions, rng, part="search", *args, **kw):
            i = len(play.searches.get(task.name, []))
            weighed.setdefault((task.name, i), len(np.atleast_2d(thetas)))
            if part == "discover":
                discovering.setdefault((task.name, i), len(np.atleast_2d(thetas)))
            return real(task, thetas, conditions, rng, part, *args, **kw)

        play.evaluate = watched
        exploration = Exploration(play)
        focus_posture, demonstrations = exploration.focus_posture, exploration.demonstrations
        focusing = []

        def focused(name, c):
            focusing[:] = [name]
            return focus_posture(name, c)

        def demonstrated(c, primitives, seen):
            name = focusing[0]
            kept = exploration.primitives[name]
            assert all(d != c and kept[d][1] > 0 for d in primitives)
            shown[(name, len(play.searches.get(name, [])))] = set(primitives)
            return demonstrations(c, primitives, seen)

        exploration.focus_posture = focused
        exploration.demonstrations = demonstrated
        explored = exploration.run()
    for name in TINY_DETECTORS:
        producers = explored.producers[name]
        focused = [e for e in explored.log if name in e.get("competence", {})]
        searches = play.searches[name]
        for i, entry in enumerate(focused):
            c, so_far = entry["condition"], [p for p in producers if p[0] <= entry["trial"]]
            own = sum(where == c for *_, where in so_far)
            again = any(s["primitive"] == c for s in searches[:i])
            assert weighed[(name, i)] == again + (len(so_far) if foreign else own)
        for i, search in enumerate(searches):  # each search's discovery had its demos
            assert search.get("demos", 0) == len(shown.get((name, i), ()))
            if (name, i) in discovering and shown.get((name, i)):  # tried first, and alone
                assert discovering[(name, i)] == len(shown[(name, i)])
    assert bool(shown) == demo and (not demo or any(shown.values()))


@pytest.mark.sim
@pytest.mark.parametrize("blade_cm", [None, 0])
def test_as_primitives_R_and_P_are_checked_from_their_own_starts_within_the_budget(
    blade_cm, monkeypatch
):
    """With `learning.extrinsic.as_primitives`, R's primitives and P are learned as the event
    primitives are: each checked from its own practice starts (R's `close` from `close`, its
    hooked one from the hooked starts in turn, P from the far conditions), on at most
    `learning.search.updates` updates, its curve of the mean recorded; with
    `learning.extrinsic.blade_cm` = 0, on their search sigma unscaled (never sized at the blade)."""
    from tooluse_cli.executors import SerialExecutor
    from tooluse_cli.phases.free_play import FreePlay, learn
    from tooluse_cli.phases.free_play.extrinsic import learn_extrinsic

    updates = 2
    new = [
        "learning.extrinsic.as_primitives=true",
        "learning.search.incumbent=true",
        "learning.search.blade_cm=1.5",
        "learning.search.check_every=1",
        "learning.search.check_runs=3",
        f"learning.search.updates={updates}",
    ]
    sized = []
    real_sized = learn.blade_sigma
    monkeypatch.setattr(learn, "blade_sigma", lambda *a: sized.append(1) or real_sized(*a))
    extra = [] if blade_cm is None else [f"learning.extrinsic.blade_cm={blade_cm}"]
    cfg = load_config(overrides=TINY + new + extra)
    checked: list[tuple[str, list[str]]] = []
    with SerialExecutor(cfg) as ex:
        play = FreePlay(cfg, TINY_SEED, {}, ex)
        real = play.evaluate

        def evaluate(task, thetas, conditions, rng, part="search", *args, **kw):
            if part == "check":
                checked.append((task.name, list(conditions)))
            return real(task, thetas, conditions, rng, part, *args, **kw)

        play.evaluate = evaluate
        explored = play.explore()
        learn_extrinsic(play, explored, "R")
        learn_extrinsic(play, explored, "P")
    hooked, far = list(cfg.hooked_starts), [c for c in cfg.conditions if c != "close"]
    own = {"close": ["close"] * 3, "hooked": hooked[:3], "P": far}
    searches = play.searches["R"] + play.searches["P"]
    assert [s["primitive"] for s in searches] == ["close", "hooked", "P"]
    for s in searches:
        name = "P" if s["primitive"] == "P" else "R"
        runs = {tuple(c) for n, c in checked if n == name}
        assert tuple(own[s["primitive"]]) in runs  # its checks: its own starts
        assert len(s["shares"]) <= updates and s["mean_curve"]
    # the single start run as R's ungated search runs it, a few times a sample
    assert [s["runs"] for s in searches] == [
        cfg.learning.practice.single_condition_repeats,
        len(hooked),
        len(far),
    ]
    assert play.spent.get("R/check", 0) > 0 and play.spent.get("P/check", 0) > 0
    assert len(sized) == (3 if blade_cm is None else 0)  # R's two primitives and P
