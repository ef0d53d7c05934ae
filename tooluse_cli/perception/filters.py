"""Colour filtering of camera images (OpenCV) into toy / tool-tip / area masks, the abstraction
(small downsampled tool-toy image) and the filtered view of the paper's Fig. 3."""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from tooluse_cli.config import HsvRange, PerceptionConfig


@dataclass(frozen=True)
class Masks:
    """Boolean H x W masks of the three colours the robot filters for."""

    toy: np.ndarray
    tip: np.ndarray
    area: np.ndarray

    def counts(self) -> dict[str, int]:
        return {
            "toy": int(self.toy.sum()),
            "tip": int(self.tip.sum()),
            "area": int(self.area.sum()),
        }


def hsv_mask(hsv: np.ndarray, band: HsvRange) -> np.ndarray:
    lo_h, hi_h = band.hue
    lo = (band.saturation_min, band.value_min)
    if lo_h <= hi_h:
        m = cv2.inRange(hsv, (lo_h, *lo), (hi_h, 255, 255))
    else:  # the hue band wraps through 0 (red)
        m = cv2.inRange(hsv, (lo_h, *lo), (179, 255, 255)) | cv2.inRange(
            hsv, (0, *lo), (hi_h, 255, 255)
        )
    return m > 0


def colour_masks(rgb: np.ndarray, cfg: PerceptionConfig) -> Masks:
    hsv = cv2.cvtColor(np.ascontiguousarray(rgb), cv2.COLOR_RGB2HSV)
    return Masks(hsv_mask(hsv, cfg.toy), hsv_mask(hsv, cfg.tip), hsv_mask(hsv, cfg.area))


def downsample(mask: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    """Fraction of each grid cell the mask covers, (rows, cols) float32 in [0, 1]."""
    rows, cols = shape
    return cv2.resize(mask.astype(np.float32), (cols, rows), interpolation=cv2.INTER_AREA)


def abstraction(eye_rgb: np.ndarray, change_rgb: np.ndarray, cfg: PerceptionConfig) -> np.ndarray:
    """The tool-toy image the affordances, forward models and Q-values see: (2, rows, cols),
    channel 0 the toy, channel 1 the tool tip (from the eye's view). The toy channel comes from
    the view named by `cfg.toy_view`: by default the change view (arm and rake out of the
    scene), because at the home postures the forearm hides much of a toy lying in the
    retrieval area and the hidden part biases where the toy seems to be (docs/model.md)."""
    tip = colour_masks(eye_rgb, cfg).tip
    toy = colour_masks(change_rgb if cfg.toy_view == "change" else eye_rgb, cfg).toy
    return np.stack(
        [downsample(toy, cfg.abstraction_shape), downsample(tip, cfg.abstraction_shape)]
    )


def filtered_view(masks: Masks) -> np.ndarray:
    """What the filters keep, as an RGB picture on black (the right half of the paper's Fig. 3)."""
    out = np.zeros((*masks.toy.shape, 3), np.uint8)
    out[masks.area] = (40, 60, 255)
    out[masks.tip] = (40, 220, 40)
    out[masks.toy] = (255, 40, 40)
    return out
