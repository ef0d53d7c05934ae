"""What a trial starts from and ends in, as plain numpy data: the arm's posture and the toy's
pose. Kept apart from the Drake world (`sim/world.py`) so that what only needs states, such as
the lab's imagination or the route probe's bookkeeping, does not load pydrake."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from tooluse_cli.bodies.modelgen import TOY_HEIGHT
from tooluse_cli.config import Config


@dataclass(frozen=True)
class ToyPose:
    """Toy pose in the world: position (m) and orientation quaternion (w, x, y, z)."""

    xyz: np.ndarray
    quat_wxyz: np.ndarray = field(default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0]))

    def as_transform(self):
        """The pose as a Drake RigidTransform (loads pydrake)."""
        from pydrake.common.eigen_geometry import Quaternion
        from pydrake.math import RigidTransform

        return RigidTransform(Quaternion(self.quat_wxyz / np.linalg.norm(self.quat_wxyz)), self.xyz)

    def upright_cos(self) -> float:
        """cos of the angle between the toy's axis and the vertical (1 = standing)."""
        return float(self.as_transform().rotation().matrix()[2, 2])


@dataclass(frozen=True)
class WorldState:
    """What a trial starts from: arm posture (rad, (7,)) at rest and the toy's pose."""

    posture: np.ndarray
    toy: ToyPose


# The toy starts with its rim spheres 0.01 mm into the table, about where it rests: point contact
# only acts on overlapping pairs, so a toy placed exactly tangent would fall freely for the first
# step (3.9 mm at 20 ms steps) and bounce back.
REST_OVERLAP = 1e-5


def toy_rest_pose(xy) -> ToyPose:
    """The toy standing upright at `xy` on the table top."""
    return ToyPose(np.array([xy[0], xy[1], TOY_HEIGHT / 2 - REST_OVERLAP]))


def start_config(cfg: Config, name: str):
    """The ConditionConfig of an initial condition, or of one of R's hooked or moved starts."""
    for group in (cfg.conditions, cfg.hooked_starts, cfg.moved_starts):
        if name in group:
            return group[name]
    raise KeyError(name)


def toy_start(cfg: Config, name: str) -> np.ndarray:
    """Where the toy starts in a condition or hooked start: its toy_xy, moved by scene.toy_shift."""
    c = start_config(cfg, name)
    return np.asarray(c.toy_xy, float) + (
        np.asarray(cfg.scene.toy_shift) if cfg.scene.toy_shift else 0.0
    )


def condition_state(cfg: Config, name: str) -> WorldState:
    """The start state of an initial condition, or of one of R's hooked starts (no World needed)."""
    c = start_config(cfg, name)
    return WorldState(np.deg2rad(np.array(c.posture_deg)), toy_rest_pose(toy_start(cfg, name)))
