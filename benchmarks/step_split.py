"""How a physics step's cost splits between what it simulates: the arm's PD actuators, the toy's
contact with the table and the rake's contact with the toy. Each row times whole 5 s trials
(no pictures) in one process, the same World free play runs:

- `toy_alone`: the table and the toy at rest, no arm (a scene without the robot);
- `arm_still_toy_away`: the arm held at `close`, the toy moved out of reach, 1 m above the
  table's plane and beside it, falling freely (the arm's PD, no contact at all);
- `arm_still_toy_resting`: the arm held at `close`, the toy at rest on the table (the PD and
  the toy's three resting rim spheres);
- `arm_moving_toy_resting`: an exploratory action that does not touch the toy;
- `push`: the scripted S push from `close` (the PD, the rake on the toy, the toy on the table).

It also lists the collision pairs Drake's scene graph leaves unfiltered between the robot's,
the toy's and the table's geometries (welded bodies filtered by Drake itself), and the contact
pairs a step of each row builds at its end.

    python benchmarks/step_split.py [--reps 5] [--set KEY=VALUE] [--out FILE]

Writes benchmarks/results/step_split.json.
"""

from __future__ import annotations

import tooluse_cli  # noqa: F401  (first: it pins the portable kernels before numpy loads)

# isort: split
import argparse
import itertools
import time

import numpy as np

from common import add_variant_args, config, result_path, write_result
from tooluse_cli.bodies.state import ToyPose, WorldState
from tooluse_cli.provenance import provenance


def collision_pairs(scene) -> dict[str, int]:
    """Unfiltered collision-geometry pairs by the bodies' groups (robot, toy, table)."""
    plant, inspector = scene.plant, scene.scene_graph.model_inspector()
    groups: dict[str, list] = {"robot": [], "toy": [], "table": []}
    from pydrake.multibody.tree import BodyIndex

    for b in range(plant.num_bodies()):
        body = plant.get_body(BodyIndex(b))
        geoms = plant.GetCollisionGeometriesForBody(body)
        if body.index() == scene.toy.index():
            groups["toy"] += geoms
        elif scene.arm is not None and body.model_instance() in (scene.arm, scene.rake):
            groups["robot"] += geoms
        else:
            groups["table"] += geoms
    out = {}
    for a, b in itertools.combinations_with_replacement(groups, 2):
        pairs = [
            (g, h)
            for g in groups[a]
            for h in groups[b]
            if g != h and not inspector.CollisionFiltered(g, h)
        ]
        out[f"{a}-{b}"] = len(pairs) // (2 if a == b else 1)
    return out


def contacts_now(world) -> int:
    """Point contact pairs at the World's current state."""
    plant, pc = world.scene.plant, world._plant_context
    return plant.get_contact_results_output_port().Eval(pc).num_point_pair_contacts()


def timed(run, reps: int) -> tuple[float, float]:
    """(median, min) seconds of `reps` calls of run(), after one warm-up call."""
    run()
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        run()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts)), float(np.min(ts))


def toy_alone(cfg, reps: int) -> dict:
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder

    from tooluse_cli.bodies.state import condition_state
    from tooluse_cli.sim.scene import add_scene

    builder = DiagramBuilder()
    scene = add_scene(builder, cfg, robot=False)
    diagram = builder.Build()
    sim = Simulator(diagram)
    context = sim.get_mutable_context()
    default = diagram.CreateDefaultContext()
    pc = scene.plant.GetMyMutableContextFromRoot(context)
    toy = condition_state(cfg, "close").toy

    def run():
        context.SetTimeStateAndParametersFrom(default)
        scene.plant.SetFreeBodyPose(pc, scene.toy, toy.as_transform())
        sim.Initialize()
        sim.AdvanceTo(cfg.trial.duration)

    med, low = timed(run, reps)
    n = scene.plant.get_contact_results_output_port().Eval(pc).num_point_pair_contacts()
    return {"median_s": med, "min_s": low, "contacts_at_end": n, "pairs": collision_pairs(scene)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--profile", default="paper")
    add_variant_args(ap)
    args = ap.parse_args()
    cfg = config(args)
    from tooluse_cli.phases.free_play import FreePlay
    from tooluse_cli.phases.rollouts import dmp_of
    from tooluse_cli.plugins import resolve_detectors
    from tooluse_cli.sim import scripted
    from tooluse_cli.sim.world import World

    world = World(cfg)
    close = world.condition_state("close")
    hold = np.tile(close.posture[:, None], (1, 11))
    away = WorldState(close.posture, ToyPose(np.array([2.0, 2.0, 1.0]), close.toy.quat_wxyz))
    ik = scripted.BladeIK()
    push = scripted.scripted_action(ik, close.posture, cfg.conditions["close"].toy_xy, "S")
    # an exploratory action from `close` that leaves the toy where it was
    play = FreePlay(cfg, 0, resolve_detectors(cfg, None), None)
    rng = np.random.default_rng(3)
    while True:
        theta, _ = play.random_action(rng)
        moving = dmp_of(cfg).rollout(theta, close.posture)
        out = world.run_trial(moving, close, images=False)
        if np.linalg.norm(out.toy_displacement) < 1e-4:
            break
    rows = {
        "arm_still_toy_away": (hold, away),
        "arm_still_toy_resting": (hold, close),
        "arm_moving_toy_resting": (moving, close),
        "push": (push, close),
    }
    steps = int(round(cfg.trial.duration / cfg.physics.time_step))
    result = {"toy_alone": toy_alone(cfg, args.reps)}
    for name, (q, start) in rows.items():
        med, low = timed(lambda: world.run_trial(q, start, images=False), args.reps)
        result[name] = {"median_s": med, "min_s": low, "contacts_at_end": contacts_now(world)}
    result["robot_scene_pairs"] = collision_pairs(world.scene)
    for name in ["toy_alone", *rows]:
        result[name]["us_per_step"] = round(1e6 * result[name]["median_s"] / steps, 1)
    out = {
        "steps_per_trial": steps,
        "rows": result,
        "reps": args.reps,
        "provenance": provenance(cfg),
    }
    path = result_path(args, "step_split")
    write_result(path, out)


if __name__ == "__main__":
    main()
