"""A real (tiny) free-play infant: exploration in Drake, PI^BB, affordances; determinism
across executors; the explore command with its store and figures."""

import dataclasses
import json
import sqlite3

import numpy as np
import pytest

from tests.settings import TINY, TINY_DETECTORS, TINY_SEED
from tests.test_cli import tooluse
from tooluse_cli.config import load_config
from tooluse_cli.errors import UserError
from tooluse_cli.executors import LocalExecutor, SerialExecutor
from tooluse_cli.phases.free_play import FreePlay
from tooluse_cli.phases.free_play.competence import check_hits, competence_score
from tooluse_cli.phases.free_play.extrinsic import learn_extrinsic
from tooluse_cli.phases.free_play.learn import learn
from tooluse_cli.phases.free_play.search import choose
from tooluse_cli.plugins import resolve_detectors
from tooluse_cli.report import explore_summary

pytestmark = pytest.mark.sim  # every test here runs Drake or the CLI (tests/conftest.py)


@pytest.fixture(scope="module")
def serial_library(tiny_library):
    return tiny_library


def test_library_has_the_extrinsic_skills_and_reports_what_it_missed(serial_library, tiny_cfg):
    lib = serial_library
    assert {"R", "P"} <= set(lib.skills)
    assert set(lib.skills) - {"R", "P"} | set(lib.missing) == set(TINY_DETECTORS)
    for name in set(lib.skills) - {"R", "P"}:
        s = lib.skills[name]
        assert s.discovered_at_trial is not None and 1 <= s.discovered_at_trial <= 24
        assert any(name in e["events"] for e in lib.event_log)
    for s in lib.skills.values():
        assert set(s.success) == set(tiny_cfg.conditions) and all(
            0 <= v <= 1 for v in s.success.values()
        )
        assert s.affordance.inputs.shape[1] == 2 * 24 * 32
    assert lib.trials > 24 and set(lib.condition_images) == set(tiny_cfg.conditions)


def test_two_workers_learn_the_same_infant(serial_library, tiny_cfg):
    with LocalExecutor(tiny_cfg, workers=2) as ex:
        other = FreePlay(tiny_cfg, TINY_SEED, resolve_detectors(tiny_cfg, TINY_DETECTORS), ex).run()
    assert (
        other.trials_by_part == serial_library.trials_by_part
        and other.event_log == serial_library.event_log
    )
    for name, s in serial_library.skills.items():
        np.testing.assert_array_equal(other.skills[name].theta, s.theta)
        assert other.skills[name].success == s.success and other.skills[name].afforded == s.afforded


def test_explore_command_writes_summary_figures_and_reuses_the_store(tmp_path):
    args = [
        "explore",
        "--seed",
        "1",
        "--detectors",
        "T",
        "--store",
        str(tmp_path / "store"),
        "--out",
        str(tmp_path / "out"),
        "--workers",
        "2",
    ]
    for item in TINY:
        args += ["--set", item]
    first = tooluse(*args, "--json")
    assert first.returncode == 0, first.stderr
    summary = json.loads(first.stdout)
    assert summary["seed"] == 1 and summary["detectors"] == ["T"] and "reused" not in first.stderr
    assert {"R", "P"} <= set(summary["skills"])
    for s in summary["skills"].values():
        assert {"discovered_at_trial", "focuses", "competence", "success", "afforded"} <= set(s)
    for s in summary["skills"].values():  # TINY: refocus_limit 1; R and P are not checked
        assert (
            1 <= s["focuses"] <= 2 and 0 <= s["competence"] <= 1
            if s["origin"] == "event"
            else s["focuses"] == 0 and s["competence"] is None
        )
    assert (
        json.loads((tmp_path / "out" / "summary.json").read_text())["trials"] == summary["trials"]
    )
    for fig in ("fig5_exploration", "fig6_affordances"):
        assert (tmp_path / "out" / f"{fig}.png").stat().st_size > 5000
        assert (tmp_path / "out" / f"{fig}.svg").exists()
    again = tooluse(*args, "--json")
    assert again.returncode == 0 and "reused from the store" in again.stderr
    assert json.loads(again.stdout) == summary
    measured = json.loads(tooluse(*args, "--reliability-runs", "1", "--json").stdout)
    rel = measured.pop("reliability")
    assert (
        measured == summary and rel["runs"] == 1 and set(rel["success"]) == set(summary["skills"])
    )
    assert all(
        set(r) == set(summary["skills"]["R"]["success"]) and set(r.values()) <= {0.0, 1.0}
        for r in rel["success"].values()
    )


@pytest.mark.parametrize(
    "args, message",
    [
        (
            ("explore", "--detectors", "N,X"),
            "unknown IM-event detector 'X' (installed: E, N, S, T, W)",
        ),
        (("explore", "--profile", "slow"), "unknown profile 'slow'"),
    ],
)
def test_explore_bad_input(args, message, tmp_path):
    out = tooluse(*args, "--store", str(tmp_path / "s"))
    assert (
        out.returncode == 2 and message in out.stderr and len(out.stderr.strip().splitlines()) == 1
    )


def test_explore_with_a_corrupt_store_entry_says_so(tmp_path):
    from tooluse_cli.store import RunStore, library_key

    cfg = load_config(overrides=TINY)
    store = RunStore(tmp_path / "s")
    key = library_key(cfg, 2, ["T"])
    store.library_dir(key).mkdir(parents=True)
    (store.library_dir(key) / "library.json").write_text("{")
    with sqlite3.connect(tmp_path / "s" / "index.sqlite") as db:  # as if indexed, then damaged
        db.execute(
            "INSERT INTO libraries (key, seed, detectors, created, version) VALUES (?, 2, 'T', "
            "'now', 'x')",
            (key,),
        )
    args = ["explore", "--seed", "2", "--detectors", "T", "--store", str(tmp_path / "s")]
    for item in TINY:
        args += ["--set", item]
    out = tooluse(*args)
    assert (
        out.returncode == 2 and "is corrupt" in out.stderr and "tooluse store forget" in out.stderr
    )


def _occurrences(lib):  # exploration does not depend on what was learned, only novelty does
    return [(e["trial"], e["condition"], e["events"]) for e in lib.event_log]


def _check_focus(library, L):
    """The log follows the focus rule. An event is novel from its first occurrence until it is
    inhibited; it is focused on at its `learning.focus.starts`-th occurrence and, with refocus, at
    each later novel one, until a focus reaches the competence threshold or 1 +
    `learning.competence.refocus_limit` focuses were spent."""
    for name in set(library.skills) - {"P", "R"}:
        seen = [e for e in library.event_log if name in e["events"]]
        novel = [e for e in seen if name in e["novel"]]
        assert library.skills[name].discovered_at_trial == seen[0]["trial"]
        assert novel == seen[: len(novel)]
        if L.competence.refocus_limit == 0:
            assert len(novel) == min(L.focus.starts, len(seen)), (name, len(seen), len(novel))
            assert not any("competence" in e for e in seen)
            continue
        assert not any(name in e.get("competence", {}) for e in novel[: L.focus.starts - 1])
        rates = [e["competence"][name] for e in novel[L.focus.starts - 1 :]]
        # every novel occurrence from the starts-th on is a focus: a check that falls short
        # leaves the event novel, and its next occurrence makes the infant focus again
        assert len(rates) == len(novel) - (L.focus.starts - 1), (name, len(novel), rates)
        assert len(rates) <= 1 + L.competence.refocus_limit
        assert all(r < L.competence.threshold for r in rates[:-1]), (name, rates)
        # one condition's share of its runs (a curtailed check's: of up to competence_runs)
        assert all(
            any(abs(r * k - round(r * k)) < 1e-9 for k in range(1, L.competence.runs + 1))
            for r in rates
        )
        if len(novel) < len(seen):  # inhibited: competent, or out of refocuses
            assert (
                rates[-1] >= L.competence.threshold or len(rates) == 1 + L.competence.refocus_limit
            ), (name, rates)


def _learn(overrides):
    cfg = load_config(overrides=TINY + overrides)
    with SerialExecutor(cfg) as ex:
        return cfg, FreePlay(cfg, TINY_SEED, resolve_detectors(cfg, TINY_DETECTORS), ex).run()


def test_an_event_is_focused_on_at_its_kth_occurrence(tiny_library, tiny_cfg):
    """event_starts = K: the event stays novel until it has occurred K times (then its skill is
    learned from the best of those K actions); one seen fewer times is learned after exploration.
    The default, 1, focuses at the first occurrence."""
    _check_focus(tiny_library, tiny_cfg.learning)
    cfg, later = _learn(["learning.focus.starts=3", "learning.competence.refocus_limit=0"])
    _check_focus(later, cfg.learning)
    assert _occurrences(later) == _occurrences(tiny_library)
    # (Whether the later focus changes a skill's parameters depends on the draws: the first of
    # the K actions may be the best. The log above is what holds for any draw.)


def test_an_event_not_yet_produced_reliably_is_focused_on_again(tiny_library):
    """Competence-based inhibition: a skill whose check falls short of the threshold leaves its
    event novel, and the event's next occurrence makes the infant learn again."""
    # every far posture's primitive must pass (every_far): TINY's one-update primitives
    # seldom all do, so some event refocuses
    cfg, again = _learn(
        [
            "learning.competence.refocus_limit=2",
            "learning.competence.runs=4",
            "learning.competence.over=every_far",
        ]
    )
    _check_focus(again, cfg.learning)
    assert _occurrences(again) == _occurrences(tiny_library)
    focuses = {
        n: sum(n in e.get("competence", {}) for e in again.event_log) for n in TINY_DETECTORS
    }
    # A refocus happened: some event's first check fell short and the event came again (TINY's
    # skills, one update of two samples, are seldom competent; seed and config fix the draws).
    assert max(focuses.values()) >= 2, focuses
    for name, n in focuses.items():  # and each refocus followed a check short of the threshold
        rates = [e["competence"][name] for e in again.event_log if name in e.get("competence", {})]
        assert all(r < cfg.learning.competence.threshold for r in rates[: n - 1]), (name, rates)
    for name in TINY_DETECTORS:  # the skill kept is the most competent
        rates = [e["competence"][name] for e in again.event_log if name in e.get("competence", {})]
        assert again.skills[name].competence == max(rates), (name, rates)
        shown = explore_summary(again)["skills"][name]
        assert (shown["focuses"], shown["competence"]) == (focuses[name], max(rates))
    # The infant restricted to fewer detectors keeps only its own skills' competence.
    both = {
        "trial": 1,
        "condition": "close",
        "events": ["S", "T"],
        "novel": ["S", "T"],
        "competence": {"S": 0.5, "T": 1.0},
    }
    only_t = dataclasses.replace(again, event_log=[both]).for_detectors(["T"])
    assert only_t.event_log == [{**both, "events": ["T"], "novel": ["T"], "competence": {"T": 1.0}}]


@pytest.mark.parametrize("only", ["S", "T"])
def test_an_infant_with_fewer_detectors_is_the_fuller_infant_restricted(
    tiny_cfg, tiny_library, only
):
    """Free play is separable by event class: what the study relies on to grow an H2 infant
    (more detectors with age) without relearning the skills it had. Each gated primitive of
    the one-skill infant's skill is the full infant's."""
    with SerialExecutor(tiny_cfg) as ex:
        young = FreePlay(tiny_cfg, TINY_SEED, resolve_detectors(tiny_cfg, [only]), ex).run()
    derived = tiny_library.for_detectors([only])
    assert set(young.skills) == set(derived.skills) == {"P", "R", only}
    assert young.detectors == derived.detectors == [only]
    assert young.skills[only].gate is not None
    for name, a in young.skills.items():
        b = derived.skills[name]
        np.testing.assert_array_equal(a.theta, b.theta)
        for part in ("postures", "thetas") if a.gate is not None else ():
            np.testing.assert_array_equal(getattr(a.gate, part), getattr(b.gate, part))
        assert a.competence == b.competence
        assert (a.success, a.afforded, a.sources) == (b.success, b.afforded, b.sources)
        np.testing.assert_array_equal(a.affordance.targets, b.affordance.targets)
        np.testing.assert_array_equal(a.forward_model.inputs, b.forward_model.inputs)
        np.testing.assert_array_equal(a.forward_model.targets, b.forward_model.targets)
    # and it really is smaller: the other skill's executions no longer teach its forward model
    assert len(derived.skills[only].sources) < len(tiny_library.skills[only].sources)
    with pytest.raises(UserError, match="not learned with detector 'N'"):
        tiny_library.for_detectors(["N"])


class EndNear:
    """A cost with a known best: how far (rad) the arm ends from `posture`. A DMP ends at its
    goal whatever its start, so the vector aiming there is the cheaper on any noisy run."""

    name = "end-near"

    def __init__(self, posture):
        self.posture = np.asarray(posture)

    def cost(self, r) -> float:
        return float(np.linalg.norm(r.end.posture - self.posture))


def test_the_skill_kept_is_checked_on_fresh_runs(tiny_cfg):
    """A parameter vector whose one evaluation was lucky (here: a cost it never earned) is not
    kept when fresh noisy runs show a better candidate; with final_candidates = 0 it is."""
    with SerialExecutor(tiny_cfg) as ex:
        fp = FreePlay(tiny_cfg, TINY_SEED, resolve_detectors(tiny_cfg, TINY_DETECTORS), ex)
        task = EndNear(fp.states["close"].posture)
        conditions = list(fp.states)
        works = np.r_[np.zeros(70), fp.states["close"].posture]  # goes to `close`'s posture
        away = np.r_[np.zeros(70), fp.states["far_side"].posture]
        lucky = [(-10.0, away), (0.0, works)]
        rng = np.random.default_rng(0)

        def kept(play):
            F = play.L.final
            evaluate = lambda th, conds, part: play.evaluate(task, th, conds, rng, part)  # noqa: E731
            return choose(evaluate, lucky, works, conditions, F.candidates, F.repeats)

        assert np.array_equal(kept(fp), works)
        trials = fp.trials
        unchecked = FreePlay(
            load_config(overrides=TINY + ["learning.final.candidates=0"]),
            TINY_SEED,
            resolve_detectors(tiny_cfg, TINY_DETECTORS),
            ex,
        )
        assert np.array_equal(kept(unchecked), away)
    assert trials == 2 * len(conditions) and unchecked.trials == 0


def test_success_rates_come_from_fresh_noisy_runs(serial_library, tiny_cfg):
    """Shares of the runs from every condition, the same with two workers; an S that only
    moves the rake to `far_side`'s raised posture (zero DMP weights) never pushes the toy
    south, whatever the library's own rates say."""
    import dataclasses

    from tooluse_cli.bodies.state import condition_state
    from tooluse_cli.phases.reliability import success_rates

    lib = serial_library
    still = np.r_[np.zeros(70), condition_state(tiny_cfg, "far_side").posture]
    held = dataclasses.replace(
        lib, skills={**lib.skills, "S": dataclasses.replace(lib.skills["S"], theta=still)}
    )
    detectors = resolve_detectors(tiny_cfg, TINY_DETECTORS)
    with SerialExecutor(tiny_cfg) as ex:
        rates = success_rates(tiny_cfg, held, detectors, ex, runs=2)
    with LocalExecutor(tiny_cfg, workers=2) as ex:
        assert success_rates(tiny_cfg, held, detectors, ex, runs=2) == rates
    assert set(rates) == set(lib.skills) and all(
        set(r) == set(tiny_cfg.conditions) for r in rates.values()
    )
    assert all(v in (0.0, 0.5, 1.0) for r in rates.values() for v in r.values())
    assert rates["S"] == dict.fromkeys(tiny_cfg.conditions, 0.0)
    assert any(v > 0 for name, r in rates.items() if name != "S" for v in r.values())


def test_an_event_skill_is_practised_most_where_its_event_was_seen(serial_library, tiny_cfg):
    """Every PI^BB sample (and the final check) runs once from every condition and
    `learning.focus.repeats` times more from the condition whose action produced the event."""

    class Recording(SerialExecutor):
        def map(self, fn, items):
            items = list(items)
            self.starts += [start.posture.tobytes() for _, start, _ in items]
            return super().map(fn, items)

    L = tiny_cfg.learning
    for repeats in (0, 2):
        cfg = load_config(overrides=TINY + [f"learning.focus.repeats={repeats}"])
        with Recording(cfg) as ex:
            ex.starts = []
            fp = FreePlay(cfg, TINY_SEED, resolve_detectors(cfg, TINY_DETECTORS), ex)
            learn(
                fp,
                fp.tasks["S"],
                [serial_library.skills["S"].theta],
                list(fp.states),
                L.search.updates,
                seen_in=["far_side"],
            )
        runs = L.search.updates * L.search.samples + (L.final.candidates + 1) * L.final.repeats
        by_condition = {c: ex.starts.count(st.posture.tobytes()) for c, st in fp.states.items()}
        # the start itself is evaluated once from every condition, before PI^BB
        assert by_condition == {c: 1 + runs * (1 + repeats * (c == "far_side")) for c in fp.states}


def test_R_is_one_skill_with_a_primitive_per_kind_of_start(tiny_library, tiny_cfg):
    """docs/model.md, R and P: R's parameters are gated primitives, one DMP learned from `close` and
    one from the hooked starts; an execution runs the one practised nearest its start posture. The
    library still holds one skill R (one affordance, one forward model)."""
    from tooluse_cli.bodies.state import condition_state
    from tooluse_cli.motor import parameters_at

    r = tiny_library.skills["R"]
    assert r.gate is not None and r.gate.primitives == 2
    close = condition_state(tiny_cfg, "close").posture
    np.testing.assert_array_equal(parameters_at(r.parameters, close), r.theta)
    hooked = {
        name: parameters_at(r.parameters, condition_state(tiny_cfg, name).posture).tobytes()
        for name in tiny_cfg.hooked_starts
    }
    assert len(set(hooked.values())) == 1 and r.theta.tobytes() not in hooked.values()
    assert tiny_library.skills["P"].gate is None
    assert list(tiny_library.skills).count("R") == 1 and r.affordance is not None


def test_an_event_skill_runs_the_primitive_of_the_nearest_condition(tiny_library, tiny_cfg):
    """learning.focus.gated (the default): an event skill is one skill (one affordance, one
    forward model) holding one DMP per initial condition; an execution from a condition runs
    that condition's DMP, and from any other posture the DMP of the condition nearest it."""
    from tooluse_cli.bodies.state import condition_state
    from tooluse_cli.phases.rollouts import skill_job

    postures = {c: condition_state(tiny_cfg, c).posture for c in tiny_cfg.conditions}
    for name in TINY_DETECTORS:
        s = tiny_library.skills[name]
        assert s.gate is not None and len(s.gate.postures) == len(postures)
        assert s.affordance is not None and s.forward_model is not None
        assert s.gate.primitives > 1  # the conditions' searches differ (seed and config fix it)
        rows = {c: i for i, c in enumerate(postures)}
        for c, q in postures.items():
            start = condition_state(tiny_cfg, c)
            theta, *_ = skill_job(name, s.parameters, start, q, None, tiny_cfg.learning, False)
            np.testing.assert_array_equal(theta, s.gate.thetas[rows[c]])
            # postures on the way from this condition to another: the nearest condition's
            for other, q2 in postures.items():
                for f in (0.1, 0.45, 0.9):
                    at = q + f * (q2 - q)
                    near = min(postures, key=lambda k: np.linalg.norm(postures[k] - at))
                    np.testing.assert_array_equal(
                        s.gate.at(at), s.gate.thetas[rows[near]], err_msg=(c, other, f)
                    )
        np.testing.assert_array_equal(s.theta, s.gate.thetas[0])  # theta: the first's


def test_a_gated_primitive_is_searched_on_its_own_conditions_runs(tiny_library, tiny_cfg):
    """A focus of a gated event skill searches one primitive per condition: every run a
    primitive's search (its start, its updates, its final choice) makes starts from its
    condition, with `learning.focus.repeats` more a sample where the event was seen, and its
    costs are those runs' alone (each search's curve is the share of its own runs)."""
    from tooluse_cli.phases.free_play import Exploration

    class Recording(SerialExecutor):
        def map(self, fn, items):
            items = list(items)
            self.batches.append([start.posture.tobytes() for _, start, _ in items])
            return super().map(fn, items)

    L = tiny_cfg.learning
    with Recording(tiny_cfg) as ex:
        ex.batches = []
        play = FreePlay(tiny_cfg, TINY_SEED, resolve_detectors(tiny_cfg, ["S"]), ex)
        explored = Exploration(play)
        theta = tiny_library.skills["S"].gate.thetas[0]
        explored.producers["S"] = [(1, theta, "far_side")]
        explored.focus_primitives("S", [(theta, "far_side")], 0)
    where = {st.posture.tobytes(): c for c, st in play.states.items()}
    conds = list(play.states)
    searches = play.searches["S"]
    assert [s["primitive"] for s in searches] == conds
    per_search = 1 + L.search.updates + L.final.repeats  # the start, the updates, the final
    search_batches = ex.batches[: per_search * len(conds)]
    for i, c in enumerate(conds):
        own = search_batches[i * per_search : (i + 1) * per_search]
        assert {where[p] for batch in own for p in batch} == {c}, c
        runs = 1 + L.focus.repeats * (c == "far_side")
        assert searches[i]["runs"] == runs
        assert [len(b) for b in own] == [runs] + [L.search.samples * runs] * L.search.updates + [
            (L.final.candidates + 1) * runs
        ] * L.final.repeats


def test_every_trial_is_accounted_to_a_part_of_free_play(tiny_library, tiny_cfg):
    """Exploration is its budget, the affordance runs are every skill from every condition
    plus every skill after each event skill's first run, every skill has its search and final
    parts, and the kinds the explore command prints cover every part. (That the parts sum to
    the trials is their definition, FreePlay.trials; that a void trial is counted in its part
    is test_physics' void-trial test.)"""
    from tooluse_cli.report import trials_by_kind

    lib, L, conds = tiny_library, tiny_cfg.learning, len(tiny_cfg.conditions)
    parts = lib.trials_by_part
    assert parts["explore"] == L.explore.trials
    events = [n for n, s in lib.skills.items() if s.origin == "event"]
    assert parts["affordances"] == len(lib.skills) * conds * L.affordance.repeats + len(
        events
    ) * conds * len(lib.skills)
    for name in lib.skills:
        assert parts[f"{name}/search"] > 0 and parts[f"{name}/final"] > 0
        assert (f"{name}/competence" in parts) == (name in events)
    assert sum(trials_by_kind(lib).values()) == lib.trials


def _play(overrides):
    cfg = load_config(overrides=TINY + overrides)
    return cfg, FreePlay(
        cfg, TINY_SEED, resolve_detectors(cfg, TINY_DETECTORS), SerialExecutor(cfg)
    )


def test_a_curtailed_competence_check_settles_what_the_full_check_settles(tiny_library):
    """competence_rounds > 1: each condition's runs are the first ones of the full check (the
    same streams), it stops only once the threshold is settled for it, and the inhibition
    decision is the full check's, on fewer runs."""
    checks = {}
    for rounds in (1, 4):
        cfg, play = _play(["learning.competence.runs=8", f"learning.competence.rounds={rounds}"])
        with play.ex:
            task = play.tasks["T"]
            checks[rounds] = (
                check_hits(play, task, tiny_library.skills["T"].theta, attempt=0),
                play.trials,
            )
    (full, full_trials), (short, short_trials) = checks[1], checks[4]
    thr, n = cfg.learning.competence.threshold, 8
    may_fail = n - int(np.ceil(thr * n - 1e-9))
    for c, hits in short.items():
        assert hits == full[c][: len(hits)] and len(full[c]) == n, c
        failures = len(hits) - sum(hits)
        assert len(hits) == n or failures > may_fail or sum(hits) >= n - may_fail, (c, hits)
        assert (np.mean(hits) >= thr) == (np.mean(full[c]) >= thr), c
    assert short_trials == sum(map(len, short.values())) and full_trials == 4 * n
    assert short_trials < full_trials or all(len(h) == n for h in short.values())


def test_the_search_stops_early_once_its_mean_cost_stops_falling(tiny_library):
    """learning.search.patience: the updates end at the first one whose samples' mean cost has
    not fallen below the lowest so far for `patience` updates (recomputed here from the costs the
    optimiser saw)."""
    from tooluse_cli.motor import Plateau

    cfg, play = _play(["learning.search.updates=6", "learning.search.patience=1"])
    task, seen = play.tasks["T"], []

    class Watched:  # the real task, its costs recorded as PI^BB gets them
        name = task.name

        def cost(self, r):
            seen.append(task.cost(r))
            return seen[-1]

        def success(self, r):
            return task.success(r)

    conds = list(play.states)
    with play.ex:
        learn(play, Watched(), [tiny_library.skills["T"].theta], conds, cfg.learning.search.updates)
    per_update = cfg.learning.search.samples * len(conds)
    final = (cfg.learning.final.candidates + 1) * cfg.learning.final.repeats * len(conds)
    updates = (len(seen) - len(conds) - final) // per_update
    assert len(conds) + updates * per_update + final == len(seen)
    means = [
        np.mean(seen[len(conds) + u * per_update : len(conds) + (u + 1) * per_update])
        for u in range(updates)
    ]
    plateau = Plateau(1)
    expected = next(
        (u + 1 for u, m in enumerate(means) if plateau.stalled(m)), cfg.learning.search.updates
    )
    assert updates == expected and 2 <= updates <= 6


def test_a_replayed_focus_is_the_skill_the_infant_learned(tiny_library, tiny_cfg):
    """Exploration.replay: one event's focuses from the infant's logged exploration (no
    exploratory trials run) give exactly the skill its free play learned, its check rates and
    its trials, as free play is separable by event class."""
    from tooluse_cli.phases.free_play import Exploration

    for name in TINY_DETECTORS:
        with SerialExecutor(tiny_cfg) as ex:
            play = FreePlay(tiny_cfg, TINY_SEED, resolve_detectors(tiny_cfg, [name]), ex)
            replayed = Exploration(play).replay(tiny_library.event_log)
        gate, _, competence = replayed.learned[name]
        np.testing.assert_array_equal(gate.thetas, tiny_library.skills[name].gate.thetas)
        assert competence == tiny_library.skills[name].competence
        assert not any(k.startswith("explore") for k in play.spent)  # no exploratory trial
        focus_parts = {
            k: v for k, v in tiny_library.trials_by_part.items() if k.startswith(f"{name}/")
        }
        assert play.spent == focus_parts, (play.spent, focus_parts)


def test_R_practises_from_the_moved_starts_with_a_third_primitive(tiny_cfg):
    """learning.retrieve.moved_per_update: R gains a primitive practised from the moved starts
    (that many drawn each update), and the gate runs it from every moved start."""
    cfg = load_config(overrides=TINY + ["learning.retrieve.moved_per_update=2"])
    with SerialExecutor(cfg) as ex:
        play = FreePlay(cfg, TINY_SEED, {}, ex)
        explored = play.explore()
        gate = learn_extrinsic(play, explored, "R")
    # three searches, one a kind of start (each may keep its start unchanged: two kinds can
    # then hold equal parameters, so the kinds are told apart by what the gate runs where)
    assert len(play.searches["R"]) == 3
    hooked_n, moved_n = len(cfg.hooked_starts), len(cfg.moved_starts)
    assert len(gate.postures) == 1 + hooked_n + moved_n
    moved = {tuple(gate.at(play.practice_states[m].posture)) for m in cfg.moved_starts}
    hooked = {tuple(gate.at(play.practice_states[h].posture)) for h in cfg.hooked_starts}
    assert len(moved) == 1 and len(hooked) == 1  # one primitive for each kind of start
    assert 2 <= gate.primitives <= 3
    # PI^BB's runs: each primitive's starts judged on all its practice starts (close repeated),
    # then each update's samples from close (repeated), every hooked start, two moved starts.
    L, k = cfg.learning, max(1, len(explored.extrinsic_start["R"]))
    n, repeats = L.extrinsic.samples or L.search.samples, L.practice.single_condition_repeats
    assert play.spent["R/search"] == (
        k * (repeats + hooked_n + moved_n) + L.extrinsic.updates * n * (repeats + hooked_n + 2)
    )


def test_R_hooked_primitive_practises_k_of_its_starts_an_update(tiny_cfg):
    """learning.retrieve.hooked_per_update = k: each update's samples run from `close`
    (repeated) and k hooked starts drawn from the primitive's stream, different ones across
    updates; the start and final choice are judged on every hooked start, and the gate still
    runs the hooked primitive from each of them."""
    k, updates = 2, 3
    cfg = load_config(
        overrides=TINY
        + [f"learning.retrieve.hooked_per_update={k}", f"learning.extrinsic.updates={updates}"]
    )
    with SerialExecutor(cfg) as ex:
        play = FreePlay(cfg, TINY_SEED, {}, ex)
        practised: list[list[str]] = []
        real = play.evaluate

        def evaluate(task, thetas, conditions, rng, part="search", shares=None, **kw):
            if part == "search" and task.name == "R":
                practised.append(list(conditions))
            return real(task, thetas, conditions, rng, part, shares, **kw)

        play.evaluate = evaluate
        explored = play.explore()
        gate = learn_extrinsic(play, explored, "R")
    hooked = list(cfg.hooked_starts)
    assert len(hooked) > k
    # per primitive: the start choice, then its updates (close first, then the hooked one)
    close_runs, hooked_runs = practised[: 1 + updates], practised[1 + updates :]
    assert all(c == ["close"] for c in close_runs)
    assert sorted(hooked_runs[0]) == sorted(hooked)  # the starts judged on all of them
    drawn = hooked_runs[1:]
    assert len(drawn) == updates
    assert all(len(d) == k and len(set(d)) == k and set(d) <= set(hooked) for d in drawn)
    assert len({tuple(d) for d in drawn}) > 1  # drawn anew each update
    assert len({tuple(gate.at(play.practice_states[h].posture)) for h in hooked}) == 1
    L, n = cfg.learning, cfg.learning.extrinsic.samples or cfg.learning.search.samples
    starts, repeats = (
        max(1, len(explored.extrinsic_start["R"])),
        L.practice.single_condition_repeats,
    )
    assert play.spent["R/search"] == starts * (repeats + len(hooked)) + updates * n * (repeats + k)


class Recorded:
    """A FreePlay whose practice noise and optimiser's asks are recorded as they happen (the
    real draws and the real factory, passed through)."""

    def __init__(self, play):
        self.noise, self.asked = [], []
        real_noise, factory = play.practice_noise, play.optimiser()
        recorder, self.factory = self, factory

        def noise(rng, shape):
            self.noise.append(real_noise(rng, shape))
            return self.noise[-1]

        class Factory:
            def create(self, *args):
                opt = factory.create(*args)
                ask = opt.ask
                opt.ask = lambda: recorder.asked.append(ask().copy()) or recorder.asked[-1]
                return opt

        play.practice_noise, play.optimiser = noise, lambda: Factory()


def _search_T(overrides, theta, updates=2):
    cfg, play = _play([*overrides, f"learning.search.updates={updates}"])
    seen = Recorded(play)
    with play.ex:
        learn(play, play.tasks["T"], [theta], list(play.states), updates)
    return play, seen


def test_a_second_optimiser_runs_through_the_seam_on_the_same_motor_noise(tiny_library):
    """`learning.search.optimiser = random` is found through the plugin hook and searches
    from the same start on exactly the motor-noise draws PI^BB's search of the same skill and
    seed meets, and then asks other parameters than PI^BB."""
    theta = tiny_library.skills["T"].theta
    runs = {
        name: _search_T([f"learning.search.optimiser={name}"], theta) for name in ("pibb", "random")
    }
    (pibb, p), (rand, r) = runs["pibb"], runs["random"]
    assert (p.factory.name, r.factory.name) == ("pibb", "random")  # both found by the hook
    assert len(p.noise) == len(r.noise) > 2
    assert all(np.array_equal(a, b) for a, b in zip(p.noise, r.noise))
    # one stream key for the search, whatever the optimiser: the first asks (around the same
    # start) are the same; the second shows each updated in its own way
    assert len(p.asked) == len(r.asked) == 2 and np.array_equal(p.asked[0], r.asked[0])
    assert not np.allclose(p.asked[1], r.asked[1])
    assert pibb.spent == rand.spent
    # a learning curve per search: the start's share of events and one per update
    assert [len(s["shares"]) for s in rand.searches["T"]] == [2]


def test_common_noise_gives_every_sample_of_an_update_the_same_draws(tiny_library):
    """learning.search.common_noise: within one update every sample's run from a practice
    start has the same motor noise (the job's parameters minus the asked ones), which differs
    from run to run; without it, two samples meet different noise.
    learning.extrinsic.common_noise overrides it for R and P only."""

    class Jobs(SerialExecutor):
        def map(self, fn, items):
            items = list(items)
            self.thetas += [theta for theta, *_ in items]
            return super().map(fn, items)

    theta = tiny_library.skills["T"].theta
    cases = [  # (search.common_noise, extrinsic.common_noise, skill, common?)
        ("true", None, "T", True),
        ("false", None, "T", False),
        ("true", None, "R", True),
        ("true", "false", "R", False),
        ("true", "false", "T", True),
        ("false", "true", "R", True),
    ]
    for search, extrinsic, skill, common in cases:
        overrides = TINY + [f"learning.search.common_noise={search}"]
        if extrinsic is not None:
            overrides.append(f"learning.extrinsic.common_noise={extrinsic}")
        cfg = load_config(overrides=overrides)
        ex = Jobs(cfg)
        ex.thetas = []
        play = FreePlay(cfg, TINY_SEED, resolve_detectors(cfg, TINY_DETECTORS), ex)
        seen = Recorded(play)
        with ex:
            learn(play, play.tasks[skill], [theta], list(play.states), 1)
        conds = len(play.states)
        # the jobs: the start's runs, then the update's (sample-major), then the final's
        update = np.array(ex.thetas[conds : conds + len(seen.asked[0]) * conds])
        noise = update.reshape(len(seen.asked[0]), conds, -1) - seen.asked[0][:, None]
        assert np.allclose(noise[0], noise[1]) == common, (search, extrinsic, skill)
        assert not np.allclose(noise[0, 0], noise[0, 1])  # each run its own draw


def test_an_event_skills_focus_searches_the_shape_subspace_and_R_every_parameter(tiny_library):
    """learning.search.shape_directions = 2 (the default): an event skill's focus asks its
    optimiser for 7 x 2 shapes + 7 goals, and every parameter vector it runs is the start plus
    their span; R and P (event=False) and shape_directions = 0 search all 77 parameters."""
    from tooluse_cli.motor.subspace import shape_basis

    theta = tiny_library.skills["T"].theta
    for directions, event, dims in ((2, True, 21), (2, False, 77), (0, True, 77)):
        cfg, play = _play([f"learning.search.shape_directions={directions}"])
        seen = Recorded(play)
        with play.ex:
            learn(play, play.tasks["T"], [theta], list(play.states), 1, event=event)
        assert seen.asked[0].shape[1] == dims, (directions, event)
    B = shape_basis(cfg.learning.dmp.n_basis, 2)
    _, play = _play([])
    seen = Recorded(play)

    class Jobs(SerialExecutor):
        def map(self, fn, items):
            items = list(items)
            self.thetas += [t for t, *_ in items]
            return super().map(fn, items)

    play.ex = Jobs(play.cfg)
    play.ex.thetas = []
    with play.ex:
        learn(play, play.tasks["T"], [theta], list(play.states), 1, event=True)
    conds = len(play.states)
    runs = np.array(play.ex.thetas[conds : conds + seen.asked[0].shape[0] * conds])
    asked = theta + seen.asked[0] @ B.T  # each sample in theta space
    noise = runs.reshape(len(asked), conds, -1) - asked[:, None]
    assert np.allclose(noise[0], noise[1])  # the samples' runs differ by the asked shapes alone


def test_competence_is_the_best_far_the_best_or_the_worst_far_condition():
    """learning.competence.over: whose check rate decides inhibition."""
    rates = {"close": 1.0, "far_near_above": 0.2, "far_above": 0.9, "far_side": 0.5}
    expected = {"far": 0.9, "best": 1.0, "every_far": 0.2}
    for over, score in expected.items():
        _, play = _play([f"learning.competence.over={over}"])
        assert competence_score(play.L, rates) == score, over


MOVED_PRIMITIVE = [
    "learning.retrieve.moved_per_update=4",
    "learning.retrieve.moved_with='moved'",
    "learning.retrieve.moved_from=['w_2', 'w_4', 'e_2', 'e_4']",
    "learning.retrieve.moved_updates=1",
    "learning.retrieve.view_radius=0.04",
]


@pytest.mark.sim
def test_R_moved_primitive_runs_where_the_eye_sees_the_toy_beside_the_blade(ik):
    """R's primitive for the moved toy (`learning.retrieve.view_radius`) is keyed by where the
    eye sees the toy against the blade: it runs after a scripted sideways push from `close`
    (a push of a depth no practice start has), while `close` runs the `close` primitive and the
    state a scripted hook leaves from `far_side` (the blade behind the toy, the arm's posture
    like the moved starts') a primitive keyed by posture, as without it: the moved primitive
    does not take the far route's hooks."""
    from tooluse_cli.bodies.state import WorldState, condition_state, toy_rest_pose
    from tooluse_cli.phases.rollouts import eye_view
    from tooluse_cli.sim import scripted
    from tooluse_cli.sim.world import World

    cfg = load_config(overrides=TINY + MOVED_PRIMITIVE)
    with SerialExecutor(cfg) as ex:
        play = FreePlay(cfg, TINY_SEED, {}, ex)
        gate = learn_extrinsic(play, play.explore(), "R")
    assert gate.needs_view and len(play.searches["R"]) == 3
    practised = ["close", *cfg.hooked_starts, *cfg.learning.retrieve.moved_from]
    assert len(gate.postures) == len(practised)
    moved = {i for i, c in enumerate(practised) if c in cfg.learning.retrieve.moved_from}

    world = World(cfg)

    def runs(state) -> str:
        """The practice start whose primitive the gate runs from `state`."""
        return practised[gate.index(state.posture, eye_view(world, state))]

    close = world.condition_state("close")
    xy = cfg.conditions["close"].toy_xy
    for direction in ("W", "E"):
        push = scripted.path_around(ik, close.posture, xy, scripted.moved_push(direction, 0.05))
        end = world.run_trial(push, close, images=False).end
        assert runs(end) in cfg.learning.retrieve.moved_from, (direction, runs(end))
    assert runs(close) == "close"
    side = world.condition_state("far_side")
    hook = scripted.path_around(
        ik, side.posture, cfg.conditions["far_side"].toy_xy, [(0.04, 0, 0.09), (0.037, 0, 0.02)]
    )
    hooked = world.run_trial(hook, side, images=False).end
    assert runs(hooked) not in cfg.learning.retrieve.moved_from, runs(hooked)
    # A moved start's posture with the toy behind the blade, as at `close`: by posture alone
    # the moved primitive; as the eye sees it, the blade is behind the toy.
    w_2 = condition_state(cfg, "w_2")
    tip = world.tip_position(w_2.posture)[:2]
    behind = WorldState(w_2.posture, toy_rest_pose(tip + (-0.042, 0.0)))
    assert min(world.clearance(behind).values()) > 0
    assert runs(behind) not in cfg.learning.retrieve.moved_from, runs(behind)
    # the moved starts keyed by the eye, the others by posture
    assert np.isfinite(gate.views[sorted(moved)]).all()
    assert np.isnan(gate.views[[i for i in range(len(practised)) if i not in moved]]).all()
