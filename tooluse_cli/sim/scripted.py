"""Scripted joint trajectories that move the blade along a path (inverse kinematics).

Not the robot's way of acting (that is DMPs); used to drive known pushes and hits in tests and
benchmarks, and to solve initial-condition postures.
"""
from __future__ import annotations

import numpy as np
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.multibody.plant import MultibodyPlant
from pydrake.solvers import Solve

from tooluse_cli.sim import kinematics as kin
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

    def solve(self, xyz, guess: np.ndarray, *, tilt_deg: float = 35.0, yaw_deg: float = 40.0,
              tol: float = 0.004, stay_near: float = 1.0, tries: int = 30, seed: int = 0
              ) -> np.ndarray | None:
        """A posture putting the blade centre at xyz, blade upright within tilt_deg and across
        the table's x within yaw_deg, near `guess`; None if none found."""
        rng = np.random.default_rng(seed)
        W = self.plant.world_frame()
        for attempt in range(tries):
            ik = InverseKinematics(self.plant, self.context, with_joint_limits=True)
            ik.AddPositionConstraint(self.tip, [0, 0, 0], W, np.asarray(xyz) - tol, np.asarray(xyz) + tol)
            ik.AddAngleBetweenVectorsConstraint(self.rake, [0, 0, 1], W, [0, 0, 1], 0, np.deg2rad(tilt_deg))
            ik.AddAngleBetweenVectorsConstraint(self.rake, [0, 1, 0], W, [0, 1, 0], 0, np.deg2rad(yaw_deg))
            prog = ik.get_mutable_prog()
            prog.AddQuadraticErrorCost(stay_near * np.eye(7), guess, ik.q())
            start = guess if attempt == 0 else rng.uniform(kin.Q_MIN, kin.Q_MAX)
            prog.SetInitialGuess(ik.q(), start)
            result = Solve(prog)
            if result.is_success():
                return result.GetSolution(ik.q())
        return None


def blade_path(ik: BladeIK, start_posture: np.ndarray, waypoints, samples: int = 101, **kw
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


def scripted_action(ik: BladeIK, start_posture: np.ndarray, toy_xy, kind: str, samples: int = 101
                    ) -> np.ndarray:
    """A known push (N, E, W, S), top strike (T) or miss, as a 7 x samples trajectory."""
    x, y = toy_xy
    waypoints = [(x + dx, y + dy, z) for dx, dy, z in SCRIPTED_ACTIONS[kind]]
    return blade_path(ik, start_posture, waypoints, samples, tilt_deg=40.0, yaw_deg=45.0)
