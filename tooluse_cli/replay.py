"""Watching the robot: one execution of a skill, replayed as a 3-D animation (Drake's Meshcat,
saved as a self-contained HTML page that opens from disk with no server) and as the robot's
camera view (an animated GIF with the outcome written on it).

The execution is the real one: the trial runs in the physics like any other, keeping its state
at every record period; the 3-D replay then poses the same scene at those states."""
from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tooluse_cli.config import Config
from tooluse_cli.mind.tasks import EXTRINSIC, make_tasks
from tooluse_cli.phases.rollouts import name_code, run_job, with_motor_noise
from tooluse_cli.sim.state import WorldState, condition_state


@dataclass(frozen=True)
class Replay:
    label: str                     # what ran: a skill, or a lab sequence's skills in order
    condition: str
    times: np.ndarray              # (K,) s, over the whole replay
    states: list[WorldState]       # the state at each time
    frames: list[np.ndarray]       # the eye's view at each time (H x W x 3, uint8)
    events: list[str]              # IM events the (last) action's change produced
    success: bool                  # the skill's own success test, or the lab's reward

    @property
    def outcome(self) -> str:
        ok = "success" if self.success else "no success"
        events = ",".join(self.events) or "no event"
        return f"{self.label} from {self.condition}: {events}; {ok}"


class Filming:
    """A TrialMap that runs every trial here, in one World, keeping each trial's states: the
    trials are the ones any executor would run (phases.rollouts.run_job)."""

    def __init__(self, world):
        self.world, self.calls = world, []      # calls: per map call, each trial's states

    def map(self, fn, items) -> list:
        done = [run_job(self.world, job, frames=True) for job in items]
        self.calls.append([states for _, states in done])
        return [rollout for rollout, _ in done]


def _replay(cfg, world, label, condition, states, events, success) -> Replay:
    times = np.arange(len(states)) * cfg.physics.record_period
    return Replay(label, condition, times, states, [world.cameras.film_frame(s) for s in states],
                  events, success)


def record_skill(cfg: Config, library, skill: str, condition: str, detectors: dict,
                 noise_run: int | None = None) -> Replay:
    """Run `skill` of `library` once from `condition` (its own parameters, or with the infant's
    motor noise from stream `noise_run`) and keep what a replay shows."""
    from tooluse_cli.sim.world import World

    theta = library.skills[skill].theta
    if noise_run is not None:
        rng = np.random.default_rng([library.seed, 0x5E7A, name_code(skill), name_code(condition), noise_run])
        theta = with_motor_noise(theta, rng, cfg.learning)
    world = World(cfg)
    start = condition_state(cfg, condition)
    rollout, states = run_job(world, (theta, start, start.posture if skill in EXTRINSIC else None), frames=True)
    tasks = make_tasks(cfg, {n: d for n, d in detectors.items() if n in library.skills})
    events = [n for n, d in detectors.items() if d.detect(rollout.change)]
    return _replay(cfg, world, skill, condition, states, events,
                   bool(tasks[skill].success(rollout)) if skill in tasks else False)


def record_lab(cfg: Config, library, skills: list[str], strategy, condition: str, sequences: int,
               detectors: dict) -> tuple[Replay, list]:
    """The lab's first test sequence in one setting, as `tooluse test-lab` runs it (the same
    random stream, so the same sequence as its example trace): the strategy learns, then the
    first batch of test sequences runs here. -> (its replay, its steps)"""
    from tooluse_cli.phases.lab import Lab, lab_rng
    from tooluse_cli.sim.world import World

    world = World(cfg)
    filming = Filming(world)
    lab = Lab(cfg, library, skills, filming, lab_rng(library.seed, strategy.name, sequences, skills, condition))
    q = lab.new_q()
    strategy.learn(lab=lab, condition=condition, sequences=sequences, q=q)
    filming.calls.clear()
    steps = lab.run_sequences(condition, q, cfg.lab.batch_sequences, learn=False)[0]
    # While it runs, the first sequence is the first trial of each batch (phases.lab).
    states = [s for call in filming.calls[:len(steps)] for s in call[0]]
    label = " then ".join(step.chosen for step in steps)
    return _replay(cfg, world, label, condition, states, [], steps[-1].reward > 0), steps


def write_html(cfg: Config, replay: Replay, path: Path) -> None:
    """The 3-D scene animated through the replay's states, as one HTML file (Meshcat's static
    page: its JavaScript and the recorded animation inline)."""
    from pydrake.geometry import Meshcat, MeshcatVisualizer, MeshcatVisualizerParams, Role
    from pydrake.systems.framework import DiagramBuilder

    from tooluse_cli.sim import kinematics as kin
    from tooluse_cli.sim.scene import add_scene

    logging.getLogger("drake").setLevel(logging.WARNING)     # not "Meshcat listening at ..."
    meshcat = Meshcat()
    builder = DiagramBuilder()
    scene = add_scene(builder, cfg, robot=True)
    visualizer = MeshcatVisualizer.AddToBuilder(
        builder, scene.scene_graph, meshcat, MeshcatVisualizerParams(role=Role.kIllustration))
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = scene.plant.GetMyMutableContextFromRoot(context)
    vis_context = visualizer.GetMyContextFromRoot(context)
    meshcat.SetProperty("/Background", "visible", False)
    meshcat.SetProperty("/Grid", "visible", False)
    meshcat.SetProperty("/Axes", "visible", False)
    meshcat.SetCameraPose(np.asarray(cfg.camera.overview_eye, float), np.asarray(cfg.camera.overview_look_at, float))
    visualizer.StartRecording(set_transforms_while_recording=False)
    for t, state in zip(replay.times, replay.states):
        context.SetTime(float(t))
        scene.plant.SetPositions(plant_context, scene.arm, kin.clip_to_range(state.posture))
        scene.plant.SetFreeBodyPose(plant_context, scene.toy, state.toy.as_transform())
        visualizer.ForcedPublish(vis_context)
    visualizer.StopRecording()
    visualizer.PublishRecording()
    path.write_text(meshcat.StaticHtml())


def write_gif(replay: Replay, path: Path, period_s: float, scale: int = 3) -> None:
    """The eye's view frame by frame, enlarged, with the outcome written under it."""
    import cv2
    from PIL import Image

    frames = []
    for t, frame in zip(replay.times, replay.frames):
        big = cv2.resize(frame, None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)
        band = np.full((28, big.shape[1], 3), 255, np.uint8)
        cv2.putText(band, f"t={t:.2f}s  {replay.outcome}", (6, 19), cv2.FONT_HERSHEY_SIMPLEX,
                    0.45, (0, 0, 0), 1, cv2.LINE_AA)
        frames.append(Image.fromarray(np.vstack([big, band])))
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=int(period_s * 1000), loop=0)
