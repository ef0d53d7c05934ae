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
    """The log follows the focus rule, posture by posture. An event is novel from a condition
    from its first occurrence there until that condition's primitive is settled; it is focused
    on at its `learning.focus.starts`-th occurrence there and at each later novel one, at most
    1 + `learning.competence.refocus_limit` times; each focus logs the event skill's
    competence, a share of a check's runs."""
    for name in set(library.skills) - {"P", "R"}:
        seen = [e for e in library.event_log if name in e["events"]]
        assert library.skills[name].discovered_at_trial == seen[0]["trial"]
        for c in {e["condition"] for e in seen}:
            here = [e for e in seen if e["condition"] == c]
            novel = [e for e in here if name in e["novel"]]
            assert novel == here[: len(novel)], (name, c)
            if L.competence.refocus_limit == 0:
                assert len(novel) == min(L.focus.starts, len(here)), (name, c, len(novel))
                assert not any("competence" in e for e in here)
                continue
            early = novel[: L.focus.starts - 1]
            assert not any(name in e.get("competence", {}) for e in early)
            # every novel occurrence from the starts-th on is a focus: a check that falls short
            # leaves the posture novel, and its next occurrence there is a refocus
            rates = [e["competence"][name] for e in novel[L.focus.starts - 1 :]]
            assert len(rates) == len(novel) - len(early), (name, c, len(novel), rates)
            assert len(rates) <= 1 + L.competence.refocus_limit, (name, c, rates)
            assert all(
                any(abs(r * k - round(r * k)) < 1e-9 for k in range(1, L.competence.runs + 1))
                for r in rates
            )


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
        if a.gate is not None:  # R after the skills it has, and after no other (test_after.py)
            assert set(a.gate.after) == set(b.gate.after) <= {only}
            for x in a.gate.after:
                np.testing.assert_array_equal(a.gate.after[x].thetas, b.gate.after[x].thetas)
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
    """An event skill is one skill (one affordance, one
    forward model) holding one DMP per initial condition; an execution from a condition runs
    that condition's DMP, and from any other posture the DMP of the condition nearest it."""
    from tooluse_cli.bodies.state import condition_state
    from tooluse_cli.phases.rollouts import skill_job

    postures = {c: condition_state(tiny_cfg, c).posture for c in tiny_cfg.conditions}
    for name in TINY_DETECTORS:
        s = tiny_library.skills[name]
        assert s.gate is not None and len(s.gate.postures) == len(postures)
        assert s.affordance is not None and s.forward_model is not None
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
    # the conditions' searches differ for some skill (seed and config fix it)
    assert any(tiny_library.skills[n].gate.primitives > 1 for n in TINY_DETECTORS)


def test_a_primitive_is_searched_and_checked_on_its_own_conditions_runs(tiny_library, tiny_cfg):
    """A focus of an event skill's primitive for condition c: every run its search (its start,
    discovery, its updates, its checks) and its competence check make starts from c, with
    `learning.focus.repeats` more a sample where the event was seen from c, and its curve is the
    share of its own runs."""
    from tooluse_cli.phases.free_play import Exploration

    class Recording(SerialExecutor):
        def map(self, fn, items):
            items = list(items)
            self.batches.append([start.posture.tobytes() for _, start, _ in items])
            return super().map(fn, items)

    L = tiny_cfg.learning
    with Recording(tiny_cfg) as ex:
        play = FreePlay(tiny_cfg, TINY_SEED, resolve_detectors(tiny_cfg, ["S"]), ex)
        explored = Exploration(play)
        theta = tiny_library.skills["S"].gate.thetas[0]
        explored.producers["S"] = [(1, theta, "far_side")]
        sizes = {}
        real = play.evaluate

        def evaluate(task, thetas, conditions, rng, part="search", *args, **kw):
            if part == "search":
                sizes.setdefault(len(play.searches.get("S", [])), set()).add(len(conditions))
            return real(task, thetas, conditions, rng, part, *args, **kw)

        play.evaluate = evaluate
        where = {st.posture.tobytes(): c for c, st in play.states.items()}
        for c in play.states:
            ex.batches = []
            explored.focus_posture("S", c)
            assert ex.batches and {where[p] for b in ex.batches for p in b} == {c}, c
    searches = play.searches["S"]
    assert [s["primitive"] for s in searches] == list(play.states)
    for i, c in enumerate(play.states):
        runs = 1 + L.focus.repeats * (c == "far_side")
        assert searches[i]["runs"] == runs and sizes[i] == {runs}, c


def test_every_trial_is_accounted_to_a_part_of_free_play(tiny_library, tiny_cfg):
    """Exploration is its budget, the affordance runs are every skill from every condition
    plus every skill after each event skill's first run, every skill has its search part, an
    event skill its checks of the mean and competence (kept by its checks, no final choice), R
    and P their final choice (R also the checks of its primitives after skills), and the kinds
    the explore command prints cover every part. (That the parts sum to the trials is their
    definition, FreePlay.trials; that a void trial is counted in its part is test_physics'
    void-trial test.)"""
    from tooluse_cli.report import trials_by_kind

    lib, L, conds = tiny_library, tiny_cfg.learning, len(tiny_cfg.conditions)
    parts = lib.trials_by_part
    assert parts["explore"] == L.explore.trials
    events = [n for n, s in lib.skills.items() if s.origin == "event"]
    assert parts["affordances"] == len(lib.skills) * conds * L.affordance.repeats + len(
        events
    ) * conds * len(lib.skills)
    for name in lib.skills:
        assert parts[f"{name}/search"] > 0
        assert (f"{name}/final" in parts) == (name not in events)
        assert (f"{name}/competence" in parts) == (name in events)
        # R checks its primitives after skills (extrinsic.learn_after), where it has some
        checked = name in events or (name == "R" and bool(lib.skills["R"].gate.after))
        assert (parts.get(f"{name}/check", 0) > 0) == checked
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
    from run to run; without it, two samples meet different noise; R and P alike."""

    class Jobs(SerialExecutor):
        def map(self, fn, items):
            items = list(items)
            self.thetas += [theta for theta, *_ in items]
            return super().map(fn, items)

    theta = tiny_library.skills["T"].theta
    cases = [("true", "T", True), ("false", "T", False), ("true", "R", True), ("false", "R", False)]
    for search, skill, common in cases:
        cfg = load_config(overrides=TINY + [f"learning.search.common_noise={search}"])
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
        assert np.allclose(noise[0], noise[1]) == common, (search, skill)
        assert not np.allclose(noise[0, 0], noise[0, 1])  # each run its own draw


def test_an_event_primitive_searches_the_shape_subspace_and_R_every_parameter(tiny_library):
    """learning.search.shape_directions = 2 (the default): an event primitive's search asks its
    optimiser for 7 x 2 shapes + 7 goals, and every parameter vector it runs is the start plus
    their span; R and P (no primitive) and shape_directions = 0 search all 77 parameters."""
    from tooluse_cli.motor.subspace import shape_basis

    theta = tiny_library.skills["T"].theta
    for directions, primitive, dims in ((2, "far_side", 21), (2, None, 77), (0, "far_side", 77)):
        cfg, play = _play([f"learning.search.shape_directions={directions}"])
        seen = Recorded(play)
        with play.ex:
            learn(play, play.tasks["T"], [theta], ["far_side"], 1, primitive=primitive)
        assert seen.asked[0].shape[1] == dims, (directions, primitive)
    B = shape_basis(cfg.learning.dmp.n_basis, 2)
    _, play = _play([])
    seen = Recorded(play)

    class Jobs(SerialExecutor):
        def map(self, fn, items):
            items = list(items)
            self.batches.append([t for t, *_ in items])
            return super().map(fn, items)

    play.ex = Jobs(play.cfg)
    play.ex.batches = []
    runs = ["far_side", "far_side"]
    with play.ex:
        learn(play, play.tasks["T"], [theta], runs, 1, primitive="far_side")
    n = seen.asked[0].shape[0]
    jobs = np.array(next(b for b in play.ex.batches if len(b) == n * len(runs)))  # its runs
    asked = theta + seen.asked[0] @ B.T  # each sample in theta space
    noise = jobs.reshape(n, len(runs), -1) - asked[:, None]
    assert np.allclose(noise[0], noise[1])  # the samples' runs differ by the asked shapes alone
    assert not np.allclose(noise[0, 0], noise[0, 1])  # each run its own draw


def test_competence_is_the_best_far_the_best_or_the_worst_far_condition():
    """learning.competence.over: whose check rate decides inhibition."""
    rates = {"close": 1.0, "far_near_above": 0.2, "far_above": 0.9, "far_side": 0.5}
    expected = {"far": 0.9, "best": 1.0, "every_far": 0.2}
    for over, score in expected.items():
        _, play = _play([f"learning.competence.over={over}"])
        assert competence_score(play.L, rates) == score, over
