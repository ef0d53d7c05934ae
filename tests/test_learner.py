"""PI^BB as its authors run it (docs/model.md, Motor skills): the incumbent, the budget a
primitive needs, discovery, and the sigma sized at the blade. The loop's tests are numpy only;
the last runs the tiny infant's free play."""

from types import SimpleNamespace

import numpy as np
import pytest

from tests.settings import TINY, TINY_DETECTORS, TINY_SEED
from tooluse_cli.config import FinalConfig, load_config
from tooluse_cli.motor.optimisers import PibbFactory
from tooluse_cli.phases.free_play.search import Checks, Discovery, Plan, search_skill

D = 12


def _search(evaluate, start, *, sigma=0.5, updates=6, fired=None, discovery=None, checks=None):
    cfg, factory = load_config(), PibbFactory()
    return search_skill(
        Plan([start], ["close"], np.full(D, sigma), updates, fired=fired),
        lambda x0, s: factory.create(x0, s, np.random.default_rng(7), 6, cfg),
        evaluate,
        FinalConfig(candidates=1, repeats=2),
        discovery=discovery,
        checks=checks,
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
def test_the_kept_skill_is_never_worse_than_its_start_on_the_same_draws(seed):
    """Without checks (R and P) the start is a final candidate: whatever the samples did, the
    skill kept costs at most what its start costs on the final choice's fresh runs, which every
    candidate meets alike, even from a start at the optimum whose one run was unlucky, with a
    sigma far wider than the bowl (broken, the start left out: something worse is kept)."""
    best = np.zeros(D)
    finals = []
    kept, _ = _search(_noisy_bowl(seed, best, finals, unlucky_start=0.5), best.copy())
    thetas = finals[0][0]
    mean_costs = np.mean([costs for _, costs in finals], axis=0)
    k = int(np.flatnonzero(np.all(thetas == kept, axis=1))[0])
    start = [i for i, th in enumerate(thetas) if np.array_equal(th, best)]
    assert start and mean_costs[k] <= mean_costs[start[0]]


def test_the_mean_is_the_first_sample_of_every_update():
    """dmpbbo's first_is_mean: each update runs the optimiser's mean beside its samples."""
    asked = []
    finals = []
    bowl = _noisy_bowl(0, np.ones(D), finals)

    def evaluate(thetas, conditions, part):
        if part == "search":
            asked.append(np.atleast_2d(thetas).copy())
        return bowl(thetas, conditions, part)

    _search(evaluate, np.zeros(D), updates=4)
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

    silent = Checks(2, lambda theta: 0.0, 0.8, stale=3)
    _, trace = _search(quiet, np.ones(D), fired=lambda: fired[0], checks=silent, updates=20)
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


def _near(target, radius):
    """A check of the mean: half its runs produce the event within `radius` of `target` (enough
    for discovery's share, short of competence)."""
    return lambda theta: 0.5 if np.linalg.norm(theta - target) < radius else 0.0


def test_discovery_searches_wide_until_its_mean_produces_the_event_then_refines_it():
    """A start that has not produced the event: the wide search runs until a check of its mean
    reaches the discovery share (here the mean within 2 of a far target), and the refinement
    starts from that mean; with nothing found in its budget, the search ends on the start."""
    target = np.full(D, 1.0)
    last = {}

    def evaluate(thetas, conditions, part):
        thetas = np.atleast_2d(thetas)
        last["hits"] = np.zeros(len(thetas))  # no sample's own runs count here: the mean's do
        last.setdefault("parts", []).append((part, thetas.copy()))
        return np.sum((thetas - target) ** 2, axis=1)

    run = _near(target, 2.0)
    wide = Discovery(updates=30, sigma=np.full(D, 0.6))
    _, trace = _search(
        evaluate,
        np.zeros(D),
        fired=lambda: last["hits"],
        discovery=wide,
        checks=Checks(2, run, 0.8),
        sigma=0.01,
        updates=2,
    )
    assert trace.discovered is not None and trace.discovered >= 2
    passed = max(i for i, (u, _) in enumerate(trace.checks) if u < 0)  # discovery's last
    assert trace.checks[passed] == (-trace.discovered, 0.5)
    found = trace.checked[passed]
    assert np.linalg.norm(found - target) < 2.0
    refine = [th for part, th in last["parts"] if part == "search"][1]
    assert np.linalg.norm(refine - found, axis=1).max() < 0.1  # narrow sigma about the find

    last.clear()
    run = _near(target, 2.0)
    none = Discovery(updates=2, sigma=np.full(D, 1e-6))
    theta, trace = _search(
        evaluate,
        np.zeros(D),
        fired=lambda: last["hits"],
        discovery=none,
        checks=Checks(2, run, 0.8),
        sigma=0.01,
        updates=5,
    )
    assert trace.discovered is None and trace.stopped == "undiscovered"
    # broken (refining what was never found): the narrow search's updates run
    assert [part for part, _ in last["parts"]].count("search") == 1
    np.testing.assert_array_equal(theta, np.zeros(D))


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
        never = Checks(2, lambda theta: 0.0, 0.8)
        _, trace = _search(
            evaluate,
            np.zeros(D),
            fired=lambda: last["hits"],
            discovery=shown,
            checks=never,
            sigma=0.01,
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

    cfg = load_config()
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

    cfg = load_config()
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

    cfg = load_config(overrides=TINY + ["learning.search.discover_updates=2"])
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
def test_a_focus_searches_the_primitive_of_the_posture_that_produced_the_event():
    """An event produced from c makes the infant search c's
    primitive alone, from c's runs, while c's is unsettled: each focus of exploration (a
    competence entry of the log) is the search of its trial's condition; each primitive is
    searched at most 1 + refocus_limit times; after exploration every posture has one."""
    from tooluse_cli.executors import LocalExecutor
    from tooluse_cli.phases.free_play import Exploration, FreePlay
    from tooluse_cli.plugins import resolve_detectors

    cfg = load_config(overrides=TINY)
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
def test_a_primitive_starts_from_the_actions_that_produced_the_event_and_discovers_by_demos():
    """A focus of c's primitive at an occurrence from c weighs, as starts, the primitive kept
    for c (a refocus) and the actions that produced the event so far, from c and elsewhere; a
    search whose start did not produce the event first weighs a demonstration of each primitive
    kept elsewhere whose check produced it."""
    from tooluse_cli.executors import LocalExecutor
    from tooluse_cli.phases.free_play import Exploration, FreePlay
    from tooluse_cli.plugins import resolve_detectors

    cfg = load_config(overrides=TINY)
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

        def demonstrated(c, primitives):
            name = focusing[0]
            kept = exploration.primitives[name]
            assert all(d != c and kept[d][1] > 0 for d in primitives)
            shown[(name, len(play.searches.get(name, [])))] = set(primitives)
            return demonstrations(c, primitives)

        exploration.focus_posture = focused
        exploration.demonstrations = demonstrated
        explored = exploration.run()
    for name in TINY_DETECTORS:
        producers = explored.producers[name]
        focused = [e for e in explored.log if name in e.get("competence", {})]
        searches = play.searches[name]
        for i, entry in enumerate(focused):
            c, so_far = entry["condition"], [p for p in producers if p[0] <= entry["trial"]]
            again = any(s["primitive"] == c for s in searches[:i])
            assert weighed[(name, i)] == again + len(so_far)
        for i, search in enumerate(searches):  # each search's discovery had its demos
            assert search.get("demos", 0) == len(shown.get((name, i), ()))
            if (name, i) in discovering and shown.get((name, i)):  # tried first, and alone
                assert discovering[(name, i)] == len(shown[(name, i)])
    assert any(shown.values()), "the tiny infant's discovery is shown a working primitive"


def test_a_practice_pool_runs_distinct_states_while_there_are_enough():
    """A pool's entries (R after a skill: that skill's ends) become its states, a permutation
    of them from the stream: distinct while the pool has enough, every state before any
    repeats, the same draw from the same stream (the checks compare), other entries kept."""
    from tooluse_cli.phases.free_play.practice import Practice
    from tooluse_cli.plugins import resolve_detectors

    cfg = load_config(overrides=TINY)
    play = Practice(cfg, TINY_SEED, resolve_detectors(cfg, TINY_DETECTORS), None)
    ends = [play.states[c] for c in play.states]  # four states stand in for a skill's ends
    play.add_pool("after S from close", ends)
    runs = ["close", *["after S from close"] * 6]
    drawn = play.drawn(runs, np.random.default_rng(1))
    assert drawn[0] == "close" and len(drawn) == 7
    members = drawn[1:]
    assert len(set(members[:4])) == 4 and set(members) <= set(play.pools["after S from close"])
    assert drawn == play.drawn(runs, np.random.default_rng(1))
    np.testing.assert_array_equal(play.posture_of("after S from close"), ends[0].posture)
