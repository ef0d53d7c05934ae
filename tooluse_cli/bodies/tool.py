"""Where the rake's blade is, from the arm's posture alone (numpy kinematics, no simulator), and
how far it is from the toy on the table: the footprint gap a directional event skill must close
(mind/tasks.EventTask; docs/model.md, Costs)."""

from __future__ import annotations

import itertools

import numpy as np

from tooluse_cli.bodies import kinematics as kin
from tooluse_cli.bodies.modelgen import BLADE_SIZE, NECK_DROP, STICK_LENGTH, TOY_HEIGHT, TOY_RADIUS

# The blade's centre (the frame `tip`) in the rake frame (models/rake.sdf).
BLADE_CENTRE = np.array([STICK_LENGTH + BLADE_SIZE[0] / 2, 0.0, -NECK_DROP])


def blade_corners(posture: np.ndarray) -> np.ndarray:
    """The blade box's eight corners in the world (8, 3) for an arm posture (rad, (7,))."""
    X = kin.rake_in_world(posture)
    half = np.array(BLADE_SIZE) / 2
    local = np.array([BLADE_CENTRE + half * s for s in itertools.product((-1, 1), repeat=3)])
    return local @ X[:3, :3].T + X[:3, 3]


def _cross(o, a, b) -> float:
    """The z of (a - o) x (b - o): > 0 when o -> a -> b turns counter-clockwise."""
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _hull(points: np.ndarray) -> np.ndarray:
    """The convex hull of 2-D points, counter-clockwise (Andrew's monotone chain)."""
    pts = sorted(map(tuple, np.round(points, 12)))

    def half(seq):
        out: list[tuple] = []
        for p in seq:
            while len(out) >= 2 and _cross(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out[:-1]

    return np.array(half(pts) + half(pts[::-1]))


def _to_polygon(point: np.ndarray, polygon: np.ndarray) -> float:
    """Distance from a 2-D point to a convex counter-clockwise polygon (0 inside it)."""
    edges = np.roll(polygon, -1, axis=0) - polygon
    rel = point - polygon
    if np.all(edges[:, 0] * rel[:, 1] - edges[:, 1] * rel[:, 0] >= 0):
        return 0.0
    t = np.clip((rel * edges).sum(1) / np.maximum((edges**2).sum(1), 1e-18), 0.0, 1.0)
    return float(np.min(np.linalg.norm(rel - t[:, None] * edges, axis=1)))


def footprint_gap(posture: np.ndarray, toy_xyz: np.ndarray) -> float:
    """How far the blade is from the toy (m): the distance between the blade's footprint (its
    outline projected onto the table) and the toy's (a circle), and, for a blade held above
    the toy's top, its height above it; 0 when they overlap."""
    corners = blade_corners(posture)
    toy = np.asarray(toy_xyz, float)
    across = max(0.0, _to_polygon(toy[:2], _hull(corners[:, :2])) - TOY_RADIUS)
    above = max(0.0, float(corners[:, 2].min()) - (toy[2] + TOY_HEIGHT / 2))
    return float(np.hypot(across, above))
