"""R after a skill (docs/model.md, R and P): practised from the ends of the skill's kept
primitives that leave the toy at the tool tip, keyed by the skill, run when that skill left the
state; an infant with fewer skills keeps R after the skills it has, bit for bit."""

from types import SimpleNamespace

import numpy as np
import pytest

from tests.settings import TINY
from tooluse_cli.bodies.state import condition_state
from tooluse_cli.config import load_config
from tooluse_cli.executors import SerialExecutor
from tooluse_cli.mind.tasks import toy_at_tip
from tooluse_cli.motor import GatedPrimitives, parameters_at
from tooluse_cli.phases.free_play import FreePlay
from tooluse_cli.phases.free_play.competence import check_hits
from tooluse_cli.phases.rollouts import name_code, repeated_jobs, run_dmp, skill_job
from tooluse_cli.plugins import resolve_detectors

# An infant whose two skills both leave the toy at the (tests' loose) tool tip within TINY's
# budget, the second of them not first in any order (so a stream keyed by an enumerated index
# shifts in the infant without the first); R after them refines whatever its start does (no
# discovery), so its primitive depends on its streams.
SEED, BOTH = 0, ["E", "S"]
pytestmark = pytest.mark.sim
AFTER = [*TINY, "learning.search.discover_updates=0"]


@pytest.fixture(scope="module")
def cfg():
    return load_config(overrides=AFTER)


def free_play(cfg, detectors):
    with SerialExecutor(cfg) as ex:
        return FreePlay(cfg, SEED, resolve_detectors(cfg, detectors), ex).run()


@pytest.fixture(scope="module")
def full(cfg):
    return free_play(cfg, BOTH)


def rollout(blade_xy, gap):
    """What toy_at_tip reads of a run: the tip's and the toy's end, the tool's gap."""
    toy = np.array([0.5, -0.1, 0.03])
    end = SimpleNamespace(toy=SimpleNamespace(xyz=toy))
    return SimpleNamespace(tip_end=np.r_[toy[:2] + blade_xy, 0.05], end=end, tool_gap=gap)


def test_the_toy_is_at_the_tip_only_behind_it_along_rs_pull_and_at_it():
    """North of the toy (behind it along R's pull), within the span across and the gap: the
    measured test (docs/results.md). Broken: any sign along x, or the gap ignored."""
    cfg = load_config()
    X = cfg.learning.extrinsic
    assert toy_at_tip(cfg, rollout([0.02, 0.0], X.tip_gap))
    assert toy_at_tip(cfg, rollout([0.02, -X.tip_span], 0.0))
    assert not toy_at_tip(cfg, rollout([-0.02, 0.0], 0.0))  # south: R's pull leaves the toy
    assert not toy_at_tip(cfg, rollout([0.02, X.tip_span + 0.005], 0.0))  # beside the blade
    assert not toy_at_tip(cfg, rollout([0.02, 0.0], X.tip_gap + 0.005))  # away from the toy


def test_R_practises_after_a_skill_from_its_check_ends_with_the_toy_at_the_tip(cfg, full):
    """The ends a competence check keeps are exactly its runs' ends that pass toy_at_tip
    (broken: every end let in), and R after each skill is practised from its pool of them."""
    with SerialExecutor(cfg) as ex:
        play = FreePlay(cfg, SEED, resolve_detectors(cfg, BOTH), ex)
        kept = rejected = 0
        for name in BOTH:
            task, gate = play.tasks[name], full.skills[name].parameters
            tips: dict = {}
            hits = check_hits(play, task, gate, 0, None, tips)
            key = (SEED, 0xC0E, name_code(name), 0)
            runs = cfg.learning.competence.runs
            rs = ex.map(run_dmp, repeated_jobs(name, gate, play.states, runs, key, cfg.learning))
            for i, c in enumerate(play.states):
                made = rs[i * runs : i * runs + len(hits[c])]
                want = [r.end for r in made if toy_at_tip(cfg, r)]
                got = tips.get(c, [])
                assert len(got) == len(want), (name, c)
                for a, b in zip(got, want):
                    np.testing.assert_array_equal(a.posture, b.posture)
                    np.testing.assert_array_equal(a.toy.xyz, b.toy.xyz)
                kept += len(want)
                rejected += len(made) - len(want)
    assert kept and rejected, "the check's ends are all on one side of the test: it tests nothing"
    assert set(full.skills["R"].gate.after) == set(BOTH)


@pytest.mark.parametrize("only", BOTH)
def test_an_infant_with_one_skill_keeps_the_fuller_infants_R_after_it(cfg, full, only):
    """Free play stays separable: the one-skill infant's R (its base and R after its skill) and
    R's affordance and forward model are the two-skill infant's restricted. Broken: R after X
    on a stream keyed by X's index among the skills; `restricted` leaving R's gate whole."""
    young, derived = free_play(cfg, [only]), full.for_detectors([only])
    a, b = young.skills["R"], derived.skills["R"]
    assert set(a.gate.after) == set(b.gate.after) == {only}
    hooked = a.gate.thetas[-1]
    assert any(not np.array_equal(t, hooked) for t in full.skills["R"].gate.after[only].thetas), (
        "R after the skill kept its start: the test cannot see its streams"
    )
    for x in a.gate.after:
        for part in ("postures", "thetas"):
            np.testing.assert_array_equal(
                getattr(a.gate.after[x], part), getattr(b.gate.after[x], part)
            )
    np.testing.assert_array_equal(a.gate.thetas, b.gate.thetas)
    assert a.sources == b.sources
    np.testing.assert_array_equal(a.affordance.targets, b.affordance.targets)
    np.testing.assert_array_equal(a.forward_model.inputs, b.forward_model.inputs)
    np.testing.assert_array_equal(a.forward_model.targets, b.forward_model.targets)


def test_R_after_a_skill_runs_where_that_skill_left_the_state_and_the_base_elsewhere(cfg):
    """The gate: after X, R's primitive after X for the nearest of X's ends (each condition's
    own); from a condition or after a skill without one (one the infant lacks, or P), the
    primitive of the nearest practice start (R's base)."""
    close, far = condition_state(cfg, "close"), condition_state(cfg, "far_side")
    hooked = condition_state(cfg, next(iter(cfg.hooked_starts)))
    theta = {k: np.full(77, float(k)) for k in range(4)}
    after = {"S": [(close.posture, theta[2]), (far.posture, theta[3])]}
    gate = GatedPrimitives.of([(close.posture, theta[0]), (hooked.posture, theta[1])], after)
    np.testing.assert_array_equal(parameters_at(gate, close.posture + 0.01, "S"), theta[2])
    np.testing.assert_array_equal(parameters_at(gate, far.posture, "S"), theta[3])
    for previous in (None, "E", "P"):
        np.testing.assert_array_equal(parameters_at(gate, close.posture, previous), theta[0])
    job, *_ = skill_job("R", gate, far, close.posture, None, cfg.learning, False, "S")
    np.testing.assert_array_equal(job, theta[3])
    assert gate.restricted(["E"]).after == {} and set(gate.restricted(["S"]).after) == {"S"}


def test_the_lab_runs_R_after_the_skill_that_left_the_state(full):
    """A real step after S runs R's primitive after S (the same tip path as that primitive run
    alone, the lab's motor noise off), after a skill without one R's base."""
    from tooluse_cli.phases.lab import Lab

    quiet = load_config(overrides=[*AFTER, "lab.motor_noise=false"])
    with SerialExecutor(quiet) as ex:
        lab = Lab(quiet, full, sorted(full.skills), ex, np.random.default_rng(0))
        start = condition_state(quiet, "close")
        moved = lab.execute([start], ["S"], "close")[0].end
        gate = full.skills["R"].gate
        for after, theta in (("S", gate.at(moved.posture, "S")), ("P", gate.at(moved.posture))):
            (r,) = lab.execute([moved], ["R"], "close", after=[after])
            (alone,) = ex.map(run_dmp, [(theta, moved, start.posture)])
            np.testing.assert_array_equal(r.tip_path, alone.tip_path)
        assert not np.array_equal(gate.at(moved.posture, "S"), gate.at(moved.posture))
