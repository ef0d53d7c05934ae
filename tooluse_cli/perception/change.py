"""Change between two change images (arm and rake out of the scene): the pixel distance of the
toy masks, whether the world changed, and how the toy's image moved."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tooluse_cli.config import CameraConfig, PerceptionConfig
from tooluse_cli.perception.filters import colour_masks
from tooluse_cli.perception.geometry import mask_gap, pixel_to_table


@dataclass(frozen=True)
class ChangeObservation:
    """Input of every IM-event detector.

    distance: Euclidean distance between the toy masks (each pixel 0 or 1).
    shift_px: toy-mask centroid shift (right, down) in image pixels; NaN when a mask is empty.
    shift_m: the same shift back-projected onto the table, as (East, North) in metres: the
        robot's own directions (North = away from it, East = to its right).
    residual: distance that remains after undoing the pixel shift (the change a translation
        does not explain: the toy tipped or wobbled).
    tool_gap: after the action, how far the tool tip is from the toy as the eye sees it (m;
        `geometry.mask_gap`; inf when either is out of view or not measured): a directional
        event skill must end with the tool at the toy (mind/tasks.py).
    """

    before: np.ndarray
    after: np.ndarray
    distance: float
    shift_px: np.ndarray
    shift_m: np.ndarray
    residual: float
    changed: bool
    tool_gap: float = float("inf")

    @property
    def shift_distance(self) -> float:
        """How far the toy's image moved, on the table (m); inf when a mask was empty."""
        return float(np.hypot(*self.shift_m)) if np.all(np.isfinite(self.shift_m)) else np.inf


def _centroid(mask: np.ndarray) -> np.ndarray:
    ys, xs = np.nonzero(mask)
    return np.array([xs.mean(), ys.mean()]) if len(xs) else np.array([np.nan, np.nan])


def _shifted(mask: np.ndarray, dx: int, dy: int) -> np.ndarray:
    """mask translated by (dx, dy) pixels (right, down), zero-filled."""
    out = np.zeros_like(mask)
    h, w = mask.shape
    ys, xs = slice(max(dy, 0), h + min(dy, 0)), slice(max(dx, 0), w + min(dx, 0))
    src_y, src_x = slice(max(-dy, 0), h - max(dy, 0)), slice(max(-dx, 0), w - max(dx, 0))
    out[ys, xs] = mask[src_y, src_x]
    return out


def observe_change(
    change_before: np.ndarray,
    change_after: np.ndarray,
    cfg: PerceptionConfig,
    camera: CameraConfig,
    toy_height: float,
    eye_after: np.ndarray | None = None,
) -> ChangeObservation:
    """Compare two change images (RGB) through the toy filter; with the eye's image after the
    action, also measure how far the tool tip ended from the toy (`tool_gap`)."""
    before = colour_masks(change_before, cfg).toy
    after = colour_masks(change_after, cfg).toy
    gap = (
        float("inf")
        if eye_after is None
        else mask_gap(camera, colour_masks(eye_after, cfg).tip, after, toy_height / 2)
    )
    distance = float(np.sqrt(np.count_nonzero(before ^ after)))
    c0, c1 = _centroid(before), _centroid(after)
    d = c1 - c0
    if np.all(np.isfinite(d)):
        undone = _shifted(after, -int(round(d[0])), -int(round(d[1])))
        residual = float(np.sqrt(np.count_nonzero(before ^ undone)))
        # The mask centroid sees roughly the toy's middle: back-project at half its height.
        xy = pixel_to_table(camera, c1, toy_height / 2) - pixel_to_table(camera, c0, toy_height / 2)
        shift_m = np.array([-xy[1], xy[0]])  # world -y is East, +x is North
    else:
        residual, shift_m = distance, np.array([np.nan, np.nan])
    return ChangeObservation(
        before,
        after,
        distance,
        d,
        shift_m,
        residual,
        changed=distance > cfg.change_threshold,
        tool_gap=gap,
    )
