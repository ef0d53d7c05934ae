"""Physics sanity of the real Drake scene: rest, pushes, strikes, range clipping, determinism."""
import numpy as np
import pytest

from tooluse_cli.sim import kinematics as kin
from tooluse_cli.sim.scripted import scripted_action

DIRECTIONS = {"N": (1, 0), "S": (-1, 0), "E": (0, -1), "W": (0, 1)}   # world (x, y) unit vectors


@pytest.fixture(scope="module")
def outcomes(world, ik, cfg):
    """One trial of every scripted action from `close` (shared by the tests below)."""
    start = world.condition_state("close")
    xy = cfg.conditions["close"].toy_xy
    return {kind: world.run_trial(scripted_action(ik, start.posture, xy, kind), start)
            for kind in ("N", "E", "W", "S", "T", "miss")}


def hold(state, samples=11):
    return np.tile(state.posture[:, None], (1, samples))


@pytest.mark.parametrize("condition", ["close", "far_near_above", "far_above", "far_side"])
def test_every_condition_starts_at_rest_and_clear(world, condition):
    """Paper Fig. 3: the tool is close to the toy at most, never touching it or the table; so
    holding the posture moves nothing (the toy within 1 mm, the blade where its posture puts it)."""
    start = world.condition_state(condition)
    gaps = world.clearance(start)
    assert min(gaps.values()) > 0.002, gaps
    out = world.run_trial(hold(start), start, images=False)
    assert np.linalg.norm(out.toy_path - start.toy.xyz, axis=1).max() < 1e-3
    assert out.end.toy.upright_cos() > 0.9999
    assert np.linalg.norm(out.tip_path - world.tip_position(start.posture), axis=1).max() < 1e-3


def test_clearance_sees_an_overlap(world):
    start = world.condition_state("close")
    sunk = type(start)(start.posture, type(start.toy)(start.toy.xyz + [0.036, 0.0, 0.0]))
    assert world.clearance(sunk)["toy"] < 0


@pytest.mark.parametrize("kind", list(DIRECTIONS))
def test_rake_push_moves_the_toy_that_way(outcomes, kind):
    d = outcomes[kind].toy_displacement[:2]
    along = d @ np.array(DIRECTIONS[kind])
    assert along > 0.02, f"{kind}: toy moved {np.round(d, 3)}"
    assert along > abs(d @ np.array(DIRECTIONS[kind])[::-1]), f"{kind}: mostly sideways {d}"


def test_hit_from_above_changes_the_image_not_the_toys_place(outcomes, cfg):
    from tooluse_cli.perception.change import observe_change
    out = outcomes["T"]
    change = observe_change(out.images.change_before, out.images.change_after, cfg.perception,
                            cfg.camera, 0.05)
    assert change.changed
    moved = np.linalg.norm(out.toy_displacement[:2])
    assert moved < cfg.perception.jerk_shift or out.end.toy.upright_cos() < 0.9


def test_a_miss_leaves_the_toy(outcomes):
    assert np.linalg.norm(outcomes["miss"].toy_displacement) < 0.005


def test_trajectory_outside_table_i_is_clipped(world):
    start = world.condition_state("far_above")
    wild = np.tile((kin.Q_MAX + 0.5)[:, None], (1, 21))
    out = world.run_trial(wild, start, images=False)
    assert np.all(out.end.posture <= kin.Q_MAX + np.deg2rad(2))
    np.testing.assert_allclose(out.end.posture, kin.Q_MAX, atol=np.deg2rad(3))


def test_bad_trajectory_shape_is_an_error(world):
    with pytest.raises(ValueError, match="7 x T"):
        world.run_trial(np.zeros((6, 10)), world.condition_state("close"))


def test_a_non_finite_state_is_one_clear_error_and_the_world_goes_on(world, cfg):
    """What a diverging step does to the plant (a non-finite pose reaching SceneGraph), here
    from a start with a non-finite toy: a SimulationError saying so, in the process and through
    a worker; the next trial is the same as before it."""
    from tooluse_cli.errors import SimulationError
    from tooluse_cli.executors import LocalExecutor
    from tooluse_cli.phases.rollouts import run_dmp
    from tooluse_cli.sim.world import ToyPose, WorldState

    start = world.condition_state("close")
    broken = WorldState(start.posture, ToyPose(np.array([0.55, -0.28, np.nan])))
    before = world.run_trial(hold(start), start, images=False)
    for images in (False, True):
        with pytest.raises(SimulationError, match=r"physics diverged .* toy at \[0\.55, -0\.28, nan\]"):
            world.run_trial(hold(start), broken, images=images)
    after = world.run_trial(hold(start), start, images=False)
    assert np.array_equal(before.toy_path, after.toy_path) and np.array_equal(before.end.posture, after.end.posture)
    theta = np.r_[np.zeros(70), start.posture]
    with LocalExecutor(cfg, workers=1) as ex, pytest.raises(SimulationError, match="physics.time_step"):
        ex.map(run_dmp, [(theta, broken, None)])


def test_same_trial_twice_is_bit_identical(world, ik, cfg):
    start = world.condition_state("close")
    q = scripted_action(ik, start.posture, cfg.conditions["close"].toy_xy, "S")
    a = world.run_trial(q, start)
    world.run_trial(hold(start), world.condition_state("far_side"))   # something in between
    b = world.run_trial(q, start)
    assert np.array_equal(a.tip_path, b.tip_path) and np.array_equal(a.toy_path, b.toy_path)
    assert np.array_equal(a.end.posture, b.end.posture)
    assert np.array_equal(a.images.after, b.images.after)
    assert np.array_equal(a.images.change_after, b.images.change_after)


def test_outcome_reports_paths_and_images(outcomes, cfg):
    out = outcomes["S"]
    k = int(round(cfg.trial.duration / cfg.physics.record_period)) + 1
    assert out.tip_path.shape == (k, 3) and out.toy_path.shape == (k, 3)
    for img in (out.images.before, out.images.after, out.images.change_before, out.images.change_after):
        assert img.shape == (cfg.camera.height, cfg.camera.width, 3) and img.dtype == np.uint8


def test_a_changed_condition_is_checked_only_for_overlap():
    """A user's condition may move the toy or touch it; only starting inside is refused."""
    from tooluse_cli.config import load_config
    from tooluse_cli.errors import UserError
    from tooluse_cli.sim.world import check_conditions
    check_conditions(load_config(overrides=["conditions.close.toy_xy=[0.54, -0.28]"]))
    with pytest.raises(UserError, match="'close' starts with the robot .* inside the toy"):
        check_conditions(load_config(overrides=["conditions.close.toy_xy=[0.59, -0.28]"]))


def test_a_trial_whose_physics_diverges_is_void_not_the_end_of_the_run(cfg):
    """A paper infant's free play (seed 1, host 3) met a contact the 20 ms step cannot resolve:
    Drake stops with a non-finite pose. run_dmp then voids the action (the arm holds still,
    nothing happens) and says so, and free play counts it and goes on."""
    from pathlib import Path

    from tooluse_cli.errors import SimulationError
    from tooluse_cli.executors import SerialExecutor, worker_world
    from tooluse_cli.phases.intrinsic import FreePlay
    from tooluse_cli.phases.rollouts import dmp_of
    from tooluse_cli.sim.world import ToyPose, WorldState

    z = np.load(Path(__file__).parent / "data" / "diverged_trial.npz")
    theta, start = z["theta"], WorldState(z["posture"], ToyPose(z["toy_xyz"], z["toy_quat"]))
    with SerialExecutor(cfg) as ex:
        try:
            worker_world().run_trial(dmp_of(cfg).rollout(theta, start.posture), start)
        except SimulationError:
            pass
        else:   # contact amplifies the CPU's last bit (docs/model.md, Reproducibility)
            pytest.skip("the recorded trial diverges on host 3's CPU, not on this one")
        fp = FreePlay(cfg, 0, {}, ex)
        (r,) = fp._map([(theta, start, None)])
    assert r.diverged and not r.change.changed and fp.diverged == 1 and fp.trials == 1
    np.testing.assert_allclose(r.end.toy.xyz, start.toy.xyz, atol=1e-3)
    np.testing.assert_allclose(r.end.posture, start.posture, atol=0.02)
