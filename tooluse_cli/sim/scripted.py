"""Scripted joint trajectories that move the blade along a path (inverse kinematics).

Not the robot's way of acting (that is DMPs); used to drive known pushes and hits in tests and
benchmarks, and to solve initial-condition postures.
"""

from __future__ import annotations

import numpy as np
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.multibody.plant import MultibodyPlant
from pydrake.solvers import Solve

from tooluse_cli.bodies import kinematics as kin
from tooluse_cli.sim.scene import add_arm_with_rake, make_parser


class BladeIK:
    """Arm + rake kinematics (no scene) for solving blade-centre targets."""

    def __init__(self):
        plant = MultibodyPlant(0.0)
        _, rake = add_arm_with_rake(plant, make_parser(plant))
        plant.Finalize()
        self.plant, self.context = plant, plant.CreateDefaultContext()
        self.tip = plant.GetFrameByName("tip", rake)
        self.rake = plant.GetFrameByName("rake", rake)

    def solve(
        self,
        xyz,
        guess: np.ndarray,
        *,
        tilt_deg: float = 35.0,
        yaw_deg: float = 40.0,
        tol: float = 0.004,
        stay_near: float = 1.0,
        tries: int = 30,
        seed: int = 0,
    ) -> np.ndarray | None:
        """A posture putting the blade centre at xyz, blade upright within tilt_deg and across
        the table's x within yaw_deg, near `guess`; None if none found."""
        rng = np.random.default_rng(seed)
        W = self.plant.world_frame()
        for attempt in range(tries):
            ik = InverseKinematics(self.plant, self.context, with_joint_limits=True)
            ik.AddPositionConstraint(
                self.tip, [0, 0, 0], W, np.asarray(xyz) - tol, np.asarray(xyz) + tol
            )
            ik.AddAngleBetweenVectorsConstraint(
                self.rake, [0, 0, 1], W, [0, 0, 1], 0, np.deg2rad(tilt_deg)
            )
            ik.AddAngleBetweenVectorsConstraint(
                self.rake, [0, 1, 0], W, [0, 1, 0], 0, np.deg2rad(yaw_deg)
            )
            prog = ik.get_mutable_prog()
            prog.AddQuadraticErrorCost(stay_near * np.eye(7), guess, ik.q())
            start = guess if attempt == 0 else rng.uniform(kin.Q_MIN, kin.Q_MAX)
            prog.SetInitialGuess(ik.q(), start)
            result = Solve(prog)
            if result.is_success():
                return result.GetSolution(ik.q())
        return None


def blade_path(
    ik: BladeIK, start_posture: np.ndarray, waypoints, samples: int = 101, **kw
) -> np.ndarray:
    """7 x samples trajectory from start_posture through postures reaching each waypoint
    (equally spaced in time, the first segment included), linear in joint space between them."""
    postures = [np.asarray(start_posture, float)]
    for p in waypoints:
        q = ik.solve(p, postures[-1], **kw)
        if q is None:
            raise RuntimeError(f"no posture puts the blade at {np.round(p, 3).tolist()}")
        postures.append(q)
    knots = np.linspace(0.0, 1.0, len(postures))
    s = np.linspace(0.0, 1.0, samples)
    Q = np.array(postures)
    return np.array([np.interp(s, knots, Q[:, j]) for j in range(7)])


# Blade waypoints relative to the toy's (x, y), from the `close` posture: lift clear of the toy
# first, come down beside it, push through it. T lands on the top's far edge and drags it 1.5 cm:
# the toy jerks on the spot (pressing straight down moves nothing the camera can see).
_UP, _DOWN = 0.09, 0.017
SCRIPTED_ACTIONS = {
    "S": [(0.04, 0, _DOWN), (-0.02, 0, _DOWN), (-0.08, 0, _DOWN)],
    "N": [(0.045, 0, _UP), (-0.05, 0, _UP), (-0.05, 0, _DOWN), (-0.01, 0, _DOWN), (0.03, 0, _DOWN)],
    "W": [(0.045, 0, _UP), (0, -0.08, _UP), (0, -0.08, _DOWN), (0, -0.03, _DOWN), (0, 0.03, _DOWN)],
    "E": [(0.045, 0, _UP), (0, 0.08, _UP), (0, 0.08, _DOWN), (0, 0.04, _DOWN), (0, 0.0, _DOWN)],
    "T": [(0.045, 0, _UP), (0.02, 0, _UP), (0.015, 0, 0.045), (0.0, 0, 0.045), (0.0, 0, _UP)],
    "miss": [(0.045, 0, _UP), (-0.1, -0.15, 0.08), (-0.05, -0.2, 0.1)],
}


# Where each initial condition puts the blade centre, relative to the toy's (x, y) (m), and how
# far from upright and across the table the blade may be (deg). The postures in
# config.default_conditions are these, solved by `solve_posture` (a test checks they still are).
CONDITION_BLADE = {
    "close": ((0.037, 0.0, 0.023), 20.0),  # hooked: 6 mm behind the toy's far edge
    "far_near_above": ((-0.019, -0.018, 0.092), 40.0),
    "far_above": ((-0.073, -0.082, 0.087), 40.0),
    "far_side": ((0.045, 0.13, 0.10), 40.0),
}
# R's hooked starts (config.default_hooked_starts, the toy pushed by config.HOOKED_TOY_OFFSETS):
# the blade centre relative to the toy, as event skills leave it (behind the toy, a little up).
HOOKED_BLADE = {
    "south_2": (0.037, 0.0, 0.027),
    "south_3_left": (0.04, 0.0, 0.03),
    "south_3_right": (0.04, 0.005, 0.03),
    "left_4": (0.037, -0.01, 0.025),
    "raised": (0.045, 0.0, 0.05),
}


# R's moved starts (config.default_moved_starts): where an event skill leaves the toy and the
# tool from `close`. Each is a scripted push from `close` (waypoints from the toy's start, the
# last one `depth` along the push), run in the World; the toy is then stood upright where it
# ended and the blade backed off it by BACK_OFF and lifted as much, clear of toy and table.
MOVED_PUSHES = {
    "n_2": ("N", 0.02),
    "n_4": ("N", 0.04),
    "w_2": ("W", 0.04),
    "w_4": ("W", 0.06),
    "e_2": ("E", 0.04),
    "e_4": ("E", 0.06),
}
PUSH_DIRECTIONS = {"N": (1.0, 0.0), "W": (0.0, 1.0), "E": (0.0, -1.0)}  # world (x, y)
BACK_OFF = 0.004


def moved_push(direction: str, depth: float) -> list[tuple]:
    """A push from `close` with the blade coming down on the toy's far side from `direction`
    (N from behind the robot's side, W from its right, E from its left), `depth` past where
    it comes down (blade waypoints relative to the toy's start)."""
    return {
        "N": [(0.045, 0, _UP), (-0.05, 0, _UP), (-0.05, 0, _DOWN), (-0.03 + depth, 0, _DOWN)],
        "W": [(0.045, 0, _UP), (0, -0.08, _UP), (0, -0.08, _DOWN), (0, -0.08 + depth, _DOWN)],
        "E": [(0.045, 0, _UP), (0, 0.08, _UP), (0, 0.08, _DOWN), (0, 0.08 - depth, _DOWN)],
    }[direction]


def solve_moved_starts(world, ik: BladeIK) -> dict[str, tuple[tuple, tuple]]:
    """{name: (posture_deg rounded to 0.1, toy_xy)} of MOVED_PUSHES in `world` (its config's
    `close`): what config.default_moved_starts holds (`python -m tooluse_cli.sim.scripted`)."""
    start = world.condition_state("close")
    xy = world.cfg.conditions["close"].toy_xy
    out = {}
    for name, (direction, depth) in MOVED_PUSHES.items():
        trial = world.run_trial(
            path_around(ik, start.posture, xy, moved_push(direction, depth)), start, images=False
        )
        toy = tuple(np.round(trial.end.toy.xyz[:2], 3).tolist())
        away = np.r_[-BACK_OFF * np.array(PUSH_DIRECTIONS[direction]), BACK_OFF]
        q = ik.solve(
            world.tip_position(trial.end.posture) + away,
            trial.end.posture,
            tilt_deg=45.0,
            yaw_deg=45.0,
            tol=0.001,
            stay_near=1.0,
            tries=40,
        )
        if q is None:
            raise RuntimeError(f"no posture backs the blade off the toy after the push {name}")
        out[name] = (tuple(np.round(np.rad2deg(q), 1).tolist()), toy)
    return out


def solve_posture(ik: BladeIK, blade_xyz, tolerance_deg: float, guess: np.ndarray) -> np.ndarray:
    """The posture (rad) putting the blade centre at blade_xyz (within 2 mm) near `guess`."""
    q = ik.solve(
        blade_xyz,
        guess,
        tilt_deg=tolerance_deg,
        yaw_deg=tolerance_deg,
        tol=0.002,
        stay_near=0.1,
        tries=40,
    )
    if q is None:
        raise RuntimeError(f"no posture puts the blade at {np.round(blade_xyz, 3).tolist()}")
    return q


def solve_scene_postures(toy_xy) -> dict[str, dict[str, tuple]]:
    """{"conditions" | "hooked_starts": {name: (posture_deg rounded to 0.1, toy_xy)}} for a toy
    starting at toy_xy: what config's defaults hold (`python -m tooluse_cli.sim.scripted`)."""
    from tooluse_cli.config import HOOKED_TOY_OFFSETS, default_conditions

    ik, tx, ty = BladeIK(), *toy_xy
    guesses = {n: np.deg2rad(c.posture_deg) for n, c in default_conditions().items()}
    out: dict[str, dict[str, tuple]] = {"conditions": {}, "hooked_starts": {}}
    for name, ((dx, dy, z), tol) in CONDITION_BLADE.items():
        q = solve_posture(ik, (tx + dx, ty + dy, z), tol, guesses[name])
        out["conditions"][name] = (tuple(np.round(np.rad2deg(q), 1)), (tx, ty))
    for name, (dx, dy, z) in HOOKED_BLADE.items():
        ox, oy = HOOKED_TOY_OFFSETS[name]
        toy = (round(tx + ox, 4), round(ty + oy, 4))
        q = solve_posture(ik, (toy[0] + dx, toy[1] + dy, z), 25.0, guesses["close"])
        out["hooked_starts"][name] = (tuple(np.round(np.rad2deg(q), 1)), toy)
    return out


def path_around(
    ik: BladeIK, start_posture: np.ndarray, toy_xy, waypoints, samples: int = 101
) -> np.ndarray:
    """`blade_path` through waypoints given as (dx, dy, z) from the toy's (x, y), the blade
    within 40 deg of upright and 45 deg of across the table."""
    x, y = toy_xy
    return blade_path(
        ik,
        start_posture,
        [(x + dx, y + dy, z) for dx, dy, z in waypoints],
        samples,
        tilt_deg=40.0,
        yaw_deg=45.0,
    )


def scripted_action(
    ik: BladeIK, start_posture: np.ndarray, toy_xy, kind: str, samples: int = 101
) -> np.ndarray:
    """A known push (N, E, W, S), top strike (T) or miss, as a 7 x samples trajectory."""
    return path_around(ik, start_posture, toy_xy, SCRIPTED_ACTIONS[kind], samples)


if __name__ == "__main__":
    from tooluse_cli.config import TOY_START, load_config
    from tooluse_cli.sim.world import World

    solved = solve_scene_postures(TOY_START)
    solved["moved_starts"] = solve_moved_starts(World(load_config()), BladeIK())
    for group, items in solved.items():
        print(group)
        for name, (q, toy) in items.items():
            print(f"  {name}: posture_deg={list(map(float, q))} toy_xy={list(toy)}")
