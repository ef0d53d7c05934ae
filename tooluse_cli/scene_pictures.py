"""`tooluse scene`: the camera and filtered views of the four initial conditions (paper Fig. 3),
an overview of the set-up, and scene.json with positions and mask pixel counts."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import cv2
import numpy as np

from tooluse_cli.config import Config
from tooluse_cli.perception.filters import colour_masks, filtered_view
from tooluse_cli.provenance import provenance


def _write_png(path: Path, rgb: np.ndarray) -> None:
    if not cv2.imwrite(str(path), np.ascontiguousarray(rgb[:, :, ::-1])):
        raise OSError(f"could not write {path}")


def render_scene(cfg: Config, out: Path) -> dict[str, Any]:
    from tooluse_cli.sim.world import World  # pydrake loads only when a command needs it

    world = World(cfg)
    conditions: dict[str, Any] = {}
    rows = []
    for name in cfg.conditions:
        state = world.condition_state(name)
        view = world.cameras.eye(state)
        masks = colour_masks(view, cfg.perception)
        filtered = filtered_view(masks)
        _write_png(out / f"{name}.png", view)
        _write_png(out / f"{name}-filtered.png", filtered)
        rows.append(np.hstack([view, filtered]))
        conditions[name] = {
            "toy_position": np.round(state.toy.xyz, 5).tolist(),
            "tool_tip_position": np.round(world.tip_position(state.posture), 5).tolist(),
            "posture_deg": list(cfg.conditions[name].posture_deg),
            "mask_pixels": masks.counts(),
        }
    grid = np.vstack(rows)
    _write_png(
        out / "conditions.png", cv2.resize(grid, None, fx=2, fy=2, interpolation=cv2.INTER_NEAREST)
    )
    _write_png(out / "overview.png", world.cameras.overview(world.condition_state("close")))
    summary = {
        "image_size": [cfg.camera.width, cfg.camera.height],
        "retrieval_area": {"centre": list(cfg.scene.area_centre), "size": cfg.scene.area_size},
        "conditions": conditions,
        **provenance(cfg),
    }
    (out / "scene.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary
