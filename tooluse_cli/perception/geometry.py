"""Pinhole geometry of the robot's eye (numpy): its pose, and pixels back-projected onto the
table, so that image shifts can be read as the robot's North / East / West / South."""
from __future__ import annotations

import numpy as np

from tooluse_cli.config import CameraConfig


def look_at_rotation(eye, target) -> np.ndarray:
    """R_WC of a camera at eye looking at target (camera +z forward, +x right, +y down)."""
    z = np.asarray(target, float) - np.asarray(eye, float)
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def eye_fov_y(cam: CameraConfig) -> float:
    """Vertical field of view of iCub's eye (fx given at 320 x 240), kept at any render size."""
    return 2.0 * np.arctan(120.0 / cam.fx_at_320)


def pixel_to_table(cam: CameraConfig, uv: np.ndarray, height: float) -> np.ndarray:
    """World (x, y) where the pixel ray (u right, v down; pixel centres) meets z = height."""
    f = (cam.height / 2.0) / np.tan(eye_fov_y(cam) / 2.0)
    cx, cy = cam.width / 2.0 - 0.5, cam.height / 2.0 - 0.5
    ray = look_at_rotation(cam.eye, cam.look_at) @ np.array([(uv[0] - cx) / f, (uv[1] - cy) / f, 1.0])
    t = (height - cam.eye[2]) / ray[2]
    return (np.asarray(cam.eye) + t * ray)[:2]


def grid_to_table(cam: CameraConfig, image: np.ndarray, height: float) -> np.ndarray | None:
    """Where on the table (z = height) the toy channel of an abstraction (2, rows, cols) puts
    the toy: its centroid back-projected; None when the image holds no toy."""
    toy = np.asarray(image)[0]
    total = toy.sum()
    if total < 0.5:                      # less than half a cell of toy: nothing to see
        return None
    rows, cols = toy.shape
    ys, xs = np.mgrid[0:rows, 0:cols]
    cy, cx = (ys * toy).sum() / total, (xs * toy).sum() / total
    u = (cx + 0.5) * cam.width / cols - 0.5
    v = (cy + 0.5) * cam.height / rows - 0.5
    return pixel_to_table(cam, np.array([u, v]), height)
