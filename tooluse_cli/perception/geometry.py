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
    ray = look_at_rotation(cam.eye, cam.look_at) @ np.array(
        [(uv[0] - cx) / f, (uv[1] - cy) / f, 1.0]
    )
    t = (height - cam.eye[2]) / ray[2]
    return (np.asarray(cam.eye) + t * ray)[:2]


def grid_cells_to_table(cam: CameraConfig, shape: tuple[int, int], height: float) -> np.ndarray:
    """Where each cell centre of an abstraction grid (rows, cols) lies on the table (z =
    height): (rows, cols, 2) world (x, y)."""
    rows, cols = shape
    ys, xs = np.mgrid[0:rows, 0:cols]
    u = (xs + 0.5) * cam.width / cols - 0.5
    v = (ys + 0.5) * cam.height / rows - 0.5
    return pixels_to_table(cam, np.column_stack([u.ravel(), v.ravel()]), height).reshape(
        rows, cols, 2
    )


def grid_to_table(
    cam: CameraConfig, image: np.ndarray, height: float, channel: int = 0
) -> np.ndarray | None:
    """Where on the table (z = height) a channel of an abstraction (2, rows, cols; 0 the toy, 1
    the tool tip) puts its object: the channel's centroid back-projected; None when the image
    holds none of it."""
    mass = np.asarray(image)[channel]
    total = mass.sum()
    if total < 0.5:  # less than half a cell of it: nothing to see
        return None
    rows, cols = mass.shape
    ys, xs = np.mgrid[0:rows, 0:cols]
    cy, cx = (ys * mass).sum() / total, (xs * mass).sum() / total
    u = (cx + 0.5) * cam.width / cols - 0.5
    v = (cy + 0.5) * cam.height / rows - 0.5
    return pixel_to_table(cam, np.array([u, v]), height)


def toy_from_tip(cam: CameraConfig, image: np.ndarray, height: float) -> np.ndarray | None:
    """Where the toy lies against the tool tip as the eye sees it: the toy's place on the table
    minus the tip's (x north, y west, m), both read from the abstraction at `height`; None when
    the eye sees no toy or no tip (what gates R's primitive for the moved toy, motor/gated.py)."""
    toy, tip = grid_to_table(cam, image, height, 0), grid_to_table(cam, image, height, 1)
    return None if toy is None or tip is None else toy - tip


def pixels_to_table(cam: CameraConfig, uv: np.ndarray, height: float) -> np.ndarray:
    """`pixel_to_table` for many pixels at once: uv (n, 2) -> (n, 2) world (x, y)."""
    uv = np.asarray(uv, float).reshape(-1, 2)
    f = (cam.height / 2.0) / np.tan(eye_fov_y(cam) / 2.0)
    cx, cy = cam.width / 2.0 - 0.5, cam.height / 2.0 - 0.5
    rays = np.column_stack([(uv[:, 0] - cx) / f, (uv[:, 1] - cy) / f, np.ones(len(uv))])
    rays = rays @ look_at_rotation(cam.eye, cam.look_at).T
    t = (height - cam.eye[2]) / rays[:, 2]
    return (np.asarray(cam.eye) + t[:, None] * rays)[:, :2]


def mask_gap(cam: CameraConfig, a: np.ndarray, b: np.ndarray, height: float) -> float:
    """The smallest table-plane distance (m) between the pixels of two boolean masks, both
    back-projected at `height`; inf when either is empty. Only each mask's outline counts (the
    nearest points of two regions lie on their outlines)."""

    def outline(mask):
        inner = np.zeros_like(mask)
        inner[1:-1, 1:-1] = (
            mask[1:-1, 1:-1] & mask[:-2, 1:-1] & mask[2:, 1:-1] & mask[1:-1, :-2] & mask[1:-1, 2:]
        )
        ys, xs = np.nonzero(mask & ~inner)
        return np.column_stack([xs, ys])

    pa, pb = outline(np.asarray(a, bool)), outline(np.asarray(b, bool))
    if not len(pa) or not len(pb):
        return float("inf")
    xa, xb = pixels_to_table(cam, pa, height), pixels_to_table(cam, pb, height)
    d2 = ((xa[:, None, :] - xb[None, :, :]) ** 2).sum(-1)
    return float(np.sqrt(d2.min()))
