"""The lab's imagined goal test against the real reward: does "at least half of the toy the eye
sees lies in the area" agree with "the toy's centre is in the area"?

    python benchmarks/goal_test.py [--placements 600] [--margins 0,0.0025,0.005,0.0075,0.01]
        [--profile paper] [--store DIR] [--set KEY=VALUE ...] [--out FILE]

The toy is rendered standing at random places within 8 cm of the area's centre (the robot at
`close`, as after R), and each image's toy channel is judged by the goal test with the area
square grown by each margin (`lab.goal_area_margin`); the stored libraries' R runs (their
after-images and whether they truly retrieved) are judged the same way. Counts: real
retrievals the test misses, non-retrievals it accepts, and of those how many lie more than
1 cm from the area's edge (the abstraction's cells are about 2 cm on the table). Writes
benchmarks/results/goal_test.json.
"""

from __future__ import annotations

import tooluse_cli  # noqa: F401  (first: it pins the portable kernels before numpy loads)

# isort: split
import argparse
import json
import time
from pathlib import Path

import numpy as np

from common import RESULTS, add_variant_args, config
from tooluse_cli.bodies.state import WorldState, condition_state, toy_rest_pose
from tooluse_cli.perception.filters import abstraction
from tooluse_cli.phases.lab import area_cells, toy_in_area
from tooluse_cli.provenance import provenance
from tooluse_cli.sim.world import World
from tooluse_cli.store import RunStore


def accepted(toys: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """The lab's goal test on each toy channel (n, rows, cols)."""
    return np.array([toy_in_area(t, cells) for t in toys], bool)


def counts(inside: np.ndarray, accepted: np.ndarray, depth: np.ndarray | None = None) -> dict:
    """Misses and false acceptances; with `depth` (m inside the edge, negative outside), also
    those more than 1 cm from the edge."""
    out = {
        "in": int(inside.sum()),
        "missed": int((inside & ~accepted).sum()),
        "out": int((~inside).sum()),
        "accepted_outside": int((~inside & accepted).sum()),
    }
    if depth is not None:
        out["missed_beyond_1cm"] = int((inside & ~accepted & (depth > 0.01)).sum())
        out["accepted_beyond_1cm"] = int((~inside & accepted & (depth < -0.01)).sum())
    return out


def main() -> None:
    ap = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    ap.add_argument("--placements", type=int, default=600)
    ap.add_argument("--margins", default="0,0.0025,0.005,0.0075,0.01")
    ap.add_argument("--profile", default="paper")
    ap.add_argument("--store", type=Path, default=Path("tooluse-runs"))
    add_variant_args(ap)
    args = ap.parse_args()
    cfg = config(args)
    t0 = time.perf_counter()
    world, close = World(cfg), condition_state(cfg, "close")
    centre, half = np.asarray(cfg.scene.area_centre), cfg.scene.area_size / 2
    rng = np.random.default_rng(2026)
    toys, depth = [], []
    for _ in range(args.placements):
        d = rng.uniform(-0.08, 0.08, 2)
        state = WorldState(close.posture, toy_rest_pose(tuple(centre + d)))
        toys.append(
            abstraction(world.cameras.eye(state), world.cameras.change(state), cfg.perception)[0]
        )
        depth.append(half - np.abs(d).max())
    toys, depth = np.array(toys), np.array(depth)
    # The stored infants' R runs: after-images and whether the toy truly ended in the area.
    store = RunStore(args.store)
    runs, retrieved = [], []
    for key in store.stored_dirs():
        lib = store.get_library(key)
        if "R" in lib.skills:
            r = lib.skills["R"]
            runs += [
                t.reshape(2, *lib.condition_images["close"].shape[1:])[0]
                for t in r.forward_model.targets
            ]
            retrieved += [bool(ok > 0.5) for ok in r.affordance.targets[:, 0]]
    runs, retrieved = np.array(runs), np.array(retrieved, bool)
    shape = toys.shape[1:]
    rows = {}
    for m in (float(v) for v in args.margins.split(",")):
        cells = area_cells(cfg, shape, m)
        rows[f"{m:g}"] = {
            "cells": int(cells.sum()),
            "placements": counts(depth > 0, accepted(toys, cells), depth),
            "R_runs": counts(retrieved, accepted(runs, cells)) if len(runs) else None,
        }
        print(f"margin {m * 100:.2f} cm:", json.dumps(rows[f"{m:g}"]), flush=True)
    result = {
        "benchmark": "goal_test",
        "placements": args.placements,
        "libraries": len(store.stored_dirs()),
        "margins": rows,
        "wall_s": round(time.perf_counter() - t0, 1),
        **provenance(cfg),
    }
    out = args.out or RESULTS / "goal_test.json"
    out.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()
