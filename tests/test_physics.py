"""Physics sanity of the real Drake scene: rest, pushes, strikes, range clipping, determinism."""

import numpy as np
import pytest

from tooluse_cli.bodies import kinematics as kin

pytestmark = pytest.mark.sim  # every test here runs Drake or the CLI (tests/conftest.py)

DIRECTIONS = {"N": (1, 0), "S": (-1, 0), "E": (0, -1), "W": (0, 1)}  # world (x, y) unit vectors


def scripted():
    """tooluse_cli.sim.scripted (pydrake), imported by the tests that run it, not at collection."""
    from tooluse_cli.sim import scripted as module

    return module


@pytest.fixture(scope="module")
def outcomes(world, ik, cfg):
    """One trial of every scripted action from `close` (shared by the tests below)."""
    start = world.condition_state("close")
    xy = cfg.conditions["close"].toy_xy
    return {
        kind: world.run_trial(scripted().scripted_action(ik, start.posture, xy, kind), start)
        for kind in ("N", "E", "W", "S", "T", "miss")
    }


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
    change = observe_change(
        out.images.change_before, out.images.change_after, cfg.perception, cfg.camera, 0.05
    )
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
    from tooluse_cli.bodies.state import ToyPose, WorldState
    from tooluse_cli.errors import SimulationError
    from tooluse_cli.executors import LocalExecutor
    from tooluse_cli.phases.rollouts import run_dmp

    start = world.condition_state("close")
    broken = WorldState(start.posture, ToyPose(np.array([0.55, -0.28, np.nan])))
    before = world.run_trial(hold(start), start, images=False)
    for images in (False, True):
        with pytest.raises(
            SimulationError, match=r"physics diverged .* toy at \[0\.55, -0\.28, nan\]"
        ):
            world.run_trial(hold(start), broken, images=images)
    after = world.run_trial(hold(start), start, images=False)
    assert np.array_equal(before.toy_path, after.toy_path) and np.array_equal(
        before.end.posture, after.end.posture
    )
    theta = np.r_[np.zeros(70), start.posture]
    with (
        LocalExecutor(cfg, workers=1) as ex,
        pytest.raises(SimulationError, match="physics.time_step"),
    ):
        ex.map(run_dmp, [(theta, broken, None)])


def test_same_trial_twice_is_bit_identical(world, ik, cfg):
    start = world.condition_state("close")
    q = scripted().scripted_action(ik, start.posture, cfg.conditions["close"].toy_xy, "S")
    a = world.run_trial(q, start)
    world.run_trial(hold(start), world.condition_state("far_side"))  # something in between
    b = world.run_trial(q, start)
    assert np.array_equal(a.tip_path, b.tip_path) and np.array_equal(a.toy_path, b.toy_path)
    assert np.array_equal(a.end.posture, b.end.posture)
    assert np.array_equal(a.images.after, b.images.after)
    assert np.array_equal(a.images.change_after, b.images.change_after)


def test_outcome_reports_paths_and_images(outcomes, cfg):
    out = outcomes["S"]
    k = int(round(cfg.trial.duration / cfg.physics.record_period)) + 1
    assert out.tip_path.shape == (k, 3) and out.toy_path.shape == (k, 3)
    # the paths run from this trial's start to its end (the logged states, World._paths)
    assert np.array_equal(out.toy_path[0], out.start.toy.xyz)
    assert np.array_equal(out.toy_path[-1], out.end.toy.xyz)
    for img in (
        out.images.before,
        out.images.after,
        out.images.change_before,
        out.images.change_after,
    ):
        assert img.shape == (cfg.camera.height, cfg.camera.width, 3) and img.dtype == np.uint8


def test_a_changed_condition_is_checked_only_for_overlap():
    """A user's condition may move the toy or touch it; only starting inside is refused."""
    from tooluse_cli.config import load_config
    from tooluse_cli.errors import UserError
    from tooluse_cli.sim.world import check_conditions

    check_conditions(load_config(overrides=["conditions.close.toy_xy=[0.54, -0.28]"]))
    with pytest.raises(UserError, match="'close' starts with the robot .* inside the toy"):
        check_conditions(load_config(overrides=["conditions.close.toy_xy=[0.59, -0.28]"]))


class RaisesOnce:
    """A World whose `call`-th trial diverges (SimulationError), as a contact the physics step
    cannot resolve does; every other trial, the void action's hold included, runs as usual."""

    def __init__(self, world, call: int):
        self.world, self.call, self.calls = world, call, 0
        self.real = world.run_trial

    def __call__(self, *args, **kwargs):
        from tooluse_cli.errors import SimulationError

        self.calls += 1
        if self.calls == self.call:
            raise SimulationError("physics diverged (a non-finite pose), as seeded by the test")
        return self.real(*args, **kwargs)


def test_a_trial_whose_physics_diverges_is_void_not_the_end_of_the_run(tiny_cfg, monkeypatch):
    """A trial whose physics diverges is void: run_dmp holds the arm still for it (nothing
    happens) and says so, free play counts it in the library and goes on, and the lab's step
    says `void`."""
    from tests.settings import TINY_DETECTORS, TINY_SEED
    from tooluse_cli.executors import SerialExecutor, worker_world
    from tooluse_cli.phases.free_play import FreePlay
    from tooluse_cli.phases.lab import Lab
    from tooluse_cli.plugins import resolve_detectors

    with SerialExecutor(tiny_cfg) as ex:
        world = worker_world()
        broken = RaisesOnce(world, call=5)
        monkeypatch.setattr(world, "run_trial", broken)
        play = FreePlay(tiny_cfg, TINY_SEED, resolve_detectors(tiny_cfg, TINY_DETECTORS), ex)
        batches, run = [], play.map

        def watched(jobs, part):  # what each batch asked for and how many of it were void
            rollouts = run(jobs, part)
            batches.append((part, len(jobs), sum(r.diverged for r in rollouts)))
            return rollouts

        play.map = watched
        library = play.run()
        assert broken.calls > 5 and library.diverged_trials == 1
        # The void trial is one trial of the part it was run for: counted there, not retried
        # (no extra job) and not dropped.
        (void_part,) = [part for part, _, void in batches if void]
        asked = sum(n for part, n, _ in batches if part == void_part)
        assert library.trials_by_part[void_part] == asked, (void_part, asked)
        assert library.trials == sum(n for _, n, _ in batches)
        monkeypatch.setattr(world, "run_trial", RaisesOnce(world, call=1))
        lab = Lab(tiny_cfg, library, sorted(library.skills), ex, np.random.default_rng(0))
        start = world.condition_state("close")
        (step,) = lab.run_sequences("close", None, 1, learn=False)[0][:1]
        (r,) = lab.execute([start], ["R"], "close")  # the next trial runs as usual
    assert step.void and step.as_dict()["void"] is True and step.reward == 0.0
    assert not r.diverged


def test_a_void_action_holds_the_arm_and_changes_nothing(cfg, monkeypatch):
    from tooluse_cli.executors import SerialExecutor, worker_world
    from tooluse_cli.phases.rollouts import run_dmp

    with SerialExecutor(cfg) as ex:
        world = worker_world()
        start = world.condition_state("far_side")
        theta = np.r_[np.zeros(70), world.condition_state("close").posture]  # would move the arm
        monkeypatch.setattr(world, "run_trial", RaisesOnce(world, call=1))
        (void,) = ex.map(run_dmp, [(theta, start, None)])
        (real,) = ex.map(run_dmp, [(theta, start, None)])
    assert void.diverged and not void.change.changed
    np.testing.assert_allclose(void.end.toy.xyz, start.toy.xyz, atol=1e-3)
    np.testing.assert_allclose(void.end.posture, start.posture, atol=0.02)
    assert not real.diverged and np.abs(real.end.posture - start.posture).max() > 0.1


# ------------------------------------------------- the two-step far route (docs/model.md) -----
FAR = ["far_near_above", "far_above", "far_side"]
_UP, _DOWN = 0.09, 0.017
# Pushes of the size event skills are shaped for (the toy moved 1-5 cm), each from where a
# skill would start it: behind the toy (S), right of it (W), left of it (E).
PUSHES = {
    "S_short": [(0.04, 0, _UP), (0.037, 0, _DOWN), (0.0, 0, _DOWN)],
    "S_long": [(0.04, 0, _UP), (0.037, 0, _DOWN), (-0.02, 0, _DOWN)],
    "W": [(0.0, -0.08, _UP), (0.0, -0.08, _DOWN), (0.0, -0.015, _DOWN)],
    "E": [(0.0, 0.08, _UP), (0.0, 0.08, _DOWN), (0.0, 0.015, _DOWN)],
}


def _along(ik, world, start, waypoints, xy):
    return world.run_trial(
        scripted().path_around(ik, start.posture, xy, waypoints), start, images=False
    )


def _drag(ik, world, cfg, hooked, dy):
    """From a hook's end state, the blade kept behind the toy and drawn towards the robot until
    it is 3 cm past the area's centre, `dy` sideways from the toy (m)."""
    toy = hooked.toy.xyz
    return _along(
        ik,
        world,
        hooked,
        [(0.035, 0, 0.018), (cfg.scene.area_centre[0] + 0.03 - toy[0], dy, 0.018)],
        toy[:2],
    )


def test_the_toy_must_travel_twice_a_shaped_push_to_reach_the_area(cfg):
    """The area's nearest point is >= 6 cm from the toy's start, at least twice the push event
    skills are shaped for."""
    (x, y), (cx, cy), half = (
        cfg.conditions["close"].toy_xy,
        cfg.scene.area_centre,
        cfg.scene.area_size / 2,
    )
    gap = np.hypot(max(abs(x - cx) - half, 0.0), max(abs(y - cy) - half, 0.0))
    assert gap >= 0.06 - 1e-9 and gap >= 2 * cfg.learning.event.shaping_cap


@pytest.mark.parametrize("condition", ["close", *FAR])
def test_a_push_cannot_retrieve(world, ik, cfg, condition):
    """From every condition a push moves the toy but leaves it out of the area."""
    from tooluse_cli.mind.tasks import in_area

    start = world.condition_state(condition)
    xy = cfg.conditions[condition].toy_xy
    for kind, waypoints in PUSHES.items():
        out = _along(ik, world, start, waypoints, xy)
        moved = np.linalg.norm(out.toy_displacement[:2])
        assert 0.01 < moved < 0.06, (kind, moved)
        assert not in_area(cfg, out.end.toy.xyz), (kind, out.end.toy.xyz)


@pytest.mark.parametrize("condition", FAR)
def test_a_hook_then_a_drag_retrieves_from_far(world, ik, cfg, condition):
    """Down behind the toy (it hardly moves from the side postures; from `far_above` the blade
    comes in from the right and shoves it ~4 cm left), then a drag from where the hook left the
    tool: the toy travels ~9.5 cm and ends in the area."""
    from tooluse_cli.mind.tasks import in_area

    start = world.condition_state(condition)
    xy = cfg.conditions[condition].toy_xy
    hook = _along(ik, world, start, [(0.04, 0, _UP), (0.037, 0, 0.02)], xy)
    assert not in_area(cfg, hook.end.toy.xyz)
    drag = _drag(ik, world, cfg, hook.end, -0.005)
    assert in_area(cfg, drag.end.toy.xyz), drag.end.toy.xyz
    assert drag.toy_displacement[0] < -0.06


def test_default_postures_put_the_blade_where_the_scene_says(world, cfg):
    """config's default postures are sim.scripted's blade targets solved (within 4 mm: the IK
    tolerance and 0.1 deg rounding), so the geometry and the postures cannot drift apart
    (`python -m tooluse_cli.sim.scripted`)."""
    from tooluse_cli.config import HOOKED_TOY_OFFSETS
    from tooluse_cli.sim.scripted import CONDITION_BLADE, HOOKED_BLADE

    def blade(posture_deg):
        return world.tip_position(np.deg2rad(posture_deg))

    for name, ((dx, dy, z), _) in CONDITION_BLADE.items():
        c = cfg.conditions[name]
        assert (
            np.linalg.norm(blade(c.posture_deg) - [c.toy_xy[0] + dx, c.toy_xy[1] + dy, z]) < 0.004
        ), name
    assert set(HOOKED_BLADE) == set(cfg.hooked_starts)
    for name, (dx, dy, z) in HOOKED_BLADE.items():
        h = cfg.hooked_starts[name]
        np.testing.assert_allclose(
            h.toy_xy, np.add(cfg.conditions["close"].toy_xy, HOOKED_TOY_OFFSETS[name]), atol=1e-9
        )
        assert (
            np.linalg.norm(blade(h.posture_deg) - [h.toy_xy[0] + dx, h.toy_xy[1] + dy, z]) < 0.004
        ), name


@pytest.mark.parametrize("name", ["south_2", "south_3_left", "south_3_right", "left_4", "raised"])
def test_hooked_starts_are_behind_the_toy_clear_and_at_rest(world, cfg, name):
    """R's hooked starts: the blade north of the toy and clear of it and the table; holding the
    posture moves nothing."""
    from tooluse_cli.bodies.state import condition_state

    start = condition_state(cfg, name)
    assert min(world.clearance(start).values()) > 0.001
    assert world.tip_position(start.posture)[0] > start.toy.xyz[0] + 0.03
    out = world.run_trial(hold(start), start, images=False)
    assert np.linalg.norm(out.toy_path - start.toy.xyz, axis=1).max() < 1e-3


def test_a_rake_pressed_into_the_table_stays_on_it(world, cfg):
    """A learned N skill (paper seed 0, from `far_side`, one noisy run) whose trajectory asks for
    the blade 25 cm below the table: with soft contact (2e4 N/m) the arm pressed it 6 cm into
    the 4 cm top and under the toy. The rake and table contacts are stiff (modelgen
    RIGID_STIFFNESS): the blade centre stays above the top (its half-height is 1.5 cm)."""
    from pathlib import Path

    from tooluse_cli.bodies.state import condition_state
    from tooluse_cli.phases.rollouts import dmp_of

    z = np.load(Path(__file__).parent / "data" / "pressed_into_table.npz")
    start = condition_state(cfg, "far_side")
    np.testing.assert_allclose(z["posture"], start.posture)
    out = world.run_trial(dmp_of(cfg).rollout(z["theta"], start.posture), start, images=False)
    assert out.tip_path[:, 2].min() > 0.01


@pytest.mark.parametrize("condition", FAR)
def test_a_hook_leaves_the_tool_at_the_toy_as_the_eye_sees_it(world, ik, cfg, condition):
    """docs/model.md, Costs: a directional event skill must end with the tool at the toy (within
    `learning.event.tool_margin`, as the eye sees it): the scripted hook from every far posture
    does, and a swing that leaves the tool over the table does not."""
    from tooluse_cli.phases.rollouts import rollout_of

    start = world.condition_state(condition)
    xy = cfg.conditions[condition].toy_xy
    hook = rollout_of(
        world,
        world.run_trial(
            scripted().path_around(ik, start.posture, xy, [(0.04, 0, _UP), (0.037, 0, 0.02)]), start
        ),
    )
    assert hook.change.tool_gap <= cfg.learning.event.tool_margin, hook.change.tool_gap
    away = rollout_of(
        world,
        world.run_trial(
            scripted().path_around(ik, start.posture, xy, [(0.04, 0, _UP), (-0.02, -0.15, _UP)]),
            start,
        ),
    )
    assert away.change.tool_gap > 3 * cfg.learning.event.tool_margin, away.change.tool_gap


MOVED = ["n_2", "n_4", "w_2", "w_4", "e_2", "e_4"]


def test_moved_starts_are_what_the_scripted_pushes_leave(world, ik, cfg):
    """config's moved starts are `sim.scripted.solve_moved_starts` today (postures to 0.1 deg,
    the toy where the push left it, to the mm: regenerate them with `python -m
    tooluse_cli.sim.scripted` when the scene changes)."""
    solved = scripted().solve_moved_starts(world, ik)
    assert set(solved) == set(cfg.moved_starts) == set(MOVED)
    for name, (q, toy) in solved.items():
        given = cfg.moved_starts[name]
        np.testing.assert_allclose(given.posture_deg, q, atol=0.15, err_msg=name)
        np.testing.assert_allclose(given.toy_xy, toy, atol=0.0015, err_msg=name)


@pytest.mark.parametrize("name", MOVED)
def test_moved_starts_leave_the_toy_pushed_with_the_tool_at_it_clear_and_at_rest(world, cfg, name):
    """R's moved starts: the toy pushed 2-4 cm north, west or east (within the push limit), the
    blade within the event margin of it on the side it pushed from, clear of toy and table;
    holding the posture moves nothing."""
    from tooluse_cli.bodies.state import condition_state
    from tooluse_cli.bodies.tool import footprint_gap

    start = condition_state(cfg, name)
    moved = start.toy.xyz[:2] - np.asarray(cfg.conditions["close"].toy_xy)
    direction = {"n": (1, 0), "w": (0, 1), "e": (0, -1)}[name[0]]
    assert 0.015 < moved @ direction < cfg.learning.event.push_limit, moved
    assert min(world.clearance(start).values()) > 0.001
    assert footprint_gap(start.posture, start.toy.xyz) <= cfg.learning.event.tool_margin
    pushed_from = (world.tip_position(start.posture)[:2] - start.toy.xyz[:2]) @ direction
    assert pushed_from < 0, pushed_from  # the blade on the side the toy was pushed from
    out = world.run_trial(hold(start), start, images=False)
    assert np.linalg.norm(out.toy_path - start.toy.xyz, axis=1).max() < 1e-3


def test_the_footprint_gap_is_the_blades_distance_to_the_toy(world, cfg):
    """bodies/tool.footprint_gap, from the arm's posture alone, against Drake's own distance
    between the robot and the toy: equal (to 1 mm) wherever the blade is what is nearest."""
    from tooluse_cli.bodies.state import condition_state
    from tooluse_cli.bodies.tool import footprint_gap

    for name in ["close", *cfg.hooked_starts, *cfg.moved_starts]:
        start = condition_state(cfg, name)
        gap = footprint_gap(start.posture, start.toy.xyz)
        assert abs(gap - world.clearance(start)["toy"]) < 0.001, (name, gap)


@pytest.mark.parametrize("condition", FAR)
def test_a_hook_leaves_the_blade_at_the_toy_by_its_footprint(world, ik, cfg, condition):
    """The footprint gap after the scripted hook from every far posture is within the event
    margin, and after a swing that leaves the tool over the table it is not (3x the margin)."""
    from tooluse_cli.bodies.tool import footprint_gap

    start = world.condition_state(condition)
    xy = cfg.conditions[condition].toy_xy
    margin = cfg.learning.event.tool_margin
    for waypoints, near in (
        ([(0.04, 0, _UP), (0.037, 0, 0.02)], True),
        ([(0.04, 0, _UP), (-0.02, -0.15, _UP)], False),
    ):
        out = world.run_trial(
            scripted().path_around(ik, start.posture, xy, waypoints), start, images=False
        )
        gap = footprint_gap(out.end.posture, out.end.toy.xyz)
        assert (gap <= margin) if near else (gap > 3 * margin), (condition, near, gap)


def test_every_scripted_push_ends_with_the_blade_at_the_toy_by_its_footprint(outcomes, cfg):
    from tooluse_cli.bodies.tool import footprint_gap

    margin = cfg.learning.event.tool_margin
    for kind in ("N", "E", "W", "S"):
        out = outcomes[kind]
        assert footprint_gap(out.end.posture, out.end.toy.xyz) <= margin, kind
    miss = outcomes["miss"]
    assert footprint_gap(miss.end.posture, miss.end.toy.xyz) > 3 * margin


# A short S push from `close` (the blade north of the toy draws it 2-3 cm south), and the same
# push followed by the blade swung round at mid height to end at the toy's south side.
_DOWN = 0.017
SHORT_S = [(0.04, 0, _DOWN), (-0.01, 0, _DOWN)]
S_THEN_ROUND = SHORT_S + [
    (0.0, 0, 0.04),
    (0.0, -0.1, 0.04),
    (-0.075, -0.1, 0.04),
    (-0.075, 0.0, 0.04),
    (-0.075, 0.0, _DOWN),
    (-0.063, 0, _DOWN),
]


def test_a_push_fires_only_with_the_blade_on_the_side_it_pushed_from(world, ik, cfg):
    """learning.event.push_side (docs/model.md, Costs): both motions move the toy south within
    the push limit and end with the blade at it, and the detector sees S in both; the event
    skill's success needs the blade north of the toy at the end, so only the push that kept it
    there fires; without the rule both would."""
    from tooluse_cli.config import load_config
    from tooluse_cli.mind.tasks import make_tasks
    from tooluse_cli.phases.rollouts import rollout_of
    from tooluse_cli.plugins import resolve_detectors

    start = world.condition_state("close")
    xy = cfg.conditions["close"].toy_xy
    ruled = make_tasks(cfg, resolve_detectors(cfg, ["S"]))["S"]
    bare_cfg = load_config(overrides=["learning.event.push_side=false"])
    bare = make_tasks(bare_cfg, resolve_detectors(bare_cfg, ["S"]))["S"]
    fired = {}
    for name, waypoints in (("push", SHORT_S), ("round", S_THEN_ROUND)):
        r = rollout_of(
            world, world.run_trial(scripted().path_around(ik, start.posture, xy, waypoints), start)
        )
        moved = r.toy_displacement[:2]
        assert (
            ruled.detector.detect(r.change) and -cfg.learning.event.push_limit < moved[0] < -0.015
        )
        assert r.tool_gap <= cfg.learning.event.tool_margin, (name, r.tool_gap)
        fired[name] = (ruled.success(r), bare.success(r), float(r.tip_end[0] - r.end.toy.xyz[0]))
    assert fired["push"][:2] == (True, True) and fired["push"][2] > 0.01, fired
    assert fired["round"][:2] == (False, True) and fired["round"][2] < -0.01, fired


@pytest.mark.parametrize("name", ["w_2", "w_4", "e_2", "e_4"])
def test_a_sideways_moved_start_is_retrievable_by_going_round_the_toy(world, ik, cfg, name):
    """The states a sideways push from `close` leaves (R's moved starts: the blade beside the
    toy) are retrievable: lift the blade, come down behind the toy, drag it into the area. R
    learns none of them (0.00-0.10 even when practised, docs/results.md), so its learner, not
    the physics, stops R after `close`'s sideways pushes."""
    from tooluse_cli.bodies.state import condition_state
    from tooluse_cli.mind.tasks import in_area

    start = condition_state(cfg, name)
    toy = start.toy.xyz
    blade = world.tip_position(start.posture)[:2] - toy[:2]
    hook = _along(ik, world, start, [(*blade, _UP), (0.045, 0, _UP), (0.037, 0, 0.02)], toy[:2])
    assert not in_area(cfg, hook.end.toy.xyz)
    drag = _drag(ik, world, cfg, hook.end, cfg.scene.area_centre[1] - hook.end.toy.xyz[1])
    assert in_area(cfg, drag.end.toy.xyz), (hook.end.toy.xyz, drag.end.toy.xyz)


@pytest.mark.parametrize("name", ["n_2", "n_4"])
def test_after_a_push_north_from_close_no_posture_puts_the_blade_behind_the_toy(ik, cfg, name):
    """A push north from `close` leaves the toy where the blade cannot come down behind it
    (the upright blade at the toy's far side is out of the arm's reach): no R can follow N from
    `close` (the paper's `close` does not afford N; docs/results.md)."""
    from tooluse_cli.bodies.state import condition_state

    start = condition_state(cfg, name)
    x, y, _ = start.toy.xyz
    assert ik.solve((x + 0.037, y, 0.02), start.posture, tilt_deg=40.0, yaw_deg=45.0) is None
    close = cfg.conditions["close"].toy_xy  # where the toy starts, the blade can be put behind it
    assert (
        ik.solve((close[0] + 0.037, close[1], 0.02), start.posture, tilt_deg=40.0, yaw_deg=45.0)
        is not None
    )
