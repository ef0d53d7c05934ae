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

from tooluse_cli.bodies.state import WorldState, condition_state
from tooluse_cli.config import Config
from tooluse_cli.mind.tasks import make_tasks
from tooluse_cli.phases.rollouts import name_code, run_job, skill_job


@dataclass(frozen=True)
class Replay:
    label: str  # what ran: a skill, or a lab sequence's skills in order
    condition: str
    times: np.ndarray  # (K,) s, over the whole replay
    states: list[WorldState]  # the state at each time
    frames: list[np.ndarray]  # the eye's view at each time (H x W x 3, uint8)
    events: list[str]  # IM events the (last) action's change produced
    success: bool  # the skill's own success test, or the lab's reward

    @property
    def outcome(self) -> str:
        ok = "success" if self.success else "no success"
        events = ",".join(self.events) or "no event"
        return f"{self.label} from {self.condition}: {events}; {ok}"


class Filming:
    """A TrialMap that runs every trial here, in one World, keeping each trial's states: the
    trials are the ones any executor would run (phases.rollouts.run_job)."""

    def __init__(self, world):
        self.world, self.calls = world, []  # calls: per map call, each trial's states

    def map(self, fn, items) -> list:
        done = [run_job(self.world, job, frames=True) for job in items]
        self.calls.append([states for _, states in done])
        return [rollout for rollout, _ in done]


def _replay(cfg, world, label, condition, states, events, success) -> Replay:
    times = np.arange(len(states)) * cfg.physics.record_period
    return Replay(
        label,
        condition,
        times,
        states,
        [world.cameras.film_frame(s) for s in states],
        events,
        success,
    )


def record_skill(
    cfg: Config, library, skill: str, condition: str, detectors: dict, noise_run: int | None = None
) -> Replay:
    """Run `skill` of `library` once from `condition` (its own parameters, or with the infant's
    motor noise from stream `noise_run`) and keep what a replay shows."""
    from tooluse_cli.sim.world import World

    start = condition_state(cfg, condition)
    rng = np.random.default_rng(
        [library.seed, 0x5E7A, name_code(skill), name_code(condition), noise_run or 0]
    )
    job = skill_job(
        skill,
        library.skills[skill].parameters,
        start,
        start.posture,
        rng,
        cfg.learning,
        noise=noise_run is not None,
    )
    world = World(cfg)
    rollout, states = run_job(world, job, frames=True)
    tasks = make_tasks(cfg, {n: d for n, d in detectors.items() if n in library.skills})
    events = [n for n, d in detectors.items() if d.detect(rollout.change)]
    return _replay(
        cfg,
        world,
        skill,
        condition,
        states,
        events,
        bool(tasks[skill].success(rollout)) if skill in tasks else False,
    )


def record_lab(
    cfg: Config, library, skills: list[str], strategy, condition: str, sequences: int
) -> tuple[Replay, list[dict]]:
    """The lab's first test sequence in one setting, as `tooluse test-lab` runs it (the same
    function and random stream, so the same sequence as its example trace), with one batch of
    test sequences, all run here. -> (its replay, its steps)"""
    from tooluse_cli.phases.lab import run_infant_lab
    from tooluse_cli.sim.world import World

    world = World(cfg)
    filming = Filming(world)
    traces = run_infant_lab(
        cfg, library, skills, strategy, condition, sequences, cfg.lab.batch_sequences, filming
    )["traces"]
    # The test batch is the last map calls, one per step until its longest sequence ends; while
    # it runs, the first sequence is the first trial of each (phases.lab.Lab.run_sequences).
    steps = traces[0]
    batch = filming.calls[-max(len(t) for t in traces) :]
    states = [s for call in batch[: len(steps)] for s in call[0]]
    label = " then ".join(step["chosen"] for step in steps)
    return _replay(cfg, world, label, condition, states, [], steps[-1]["reward"] > 0), steps


class Scene3D:
    """The scene in Meshcat, posed at given states: recorded into a static page (`write_html`)
    or shown live in the browser (`Watching`)."""

    def __init__(self, cfg: Config):
        from pydrake.geometry import Meshcat, MeshcatVisualizer, MeshcatVisualizerParams, Role
        from pydrake.systems.framework import DiagramBuilder

        from tooluse_cli.sim.scene import add_scene

        logging.getLogger("drake").setLevel(logging.WARNING)  # not "Meshcat listening at ..."
        self.meshcat = Meshcat()
        builder = DiagramBuilder()
        self.scene = add_scene(builder, cfg, robot=True)
        self.visualizer = MeshcatVisualizer.AddToBuilder(
            builder,
            self.scene.scene_graph,
            self.meshcat,
            MeshcatVisualizerParams(role=Role.kIllustration),
        )
        self.context = builder.Build().CreateDefaultContext()
        self._plant = self.scene.plant.GetMyMutableContextFromRoot(self.context)
        self._vis = self.visualizer.GetMyContextFromRoot(self.context)
        for item in ("/Background", "/Grid", "/Axes"):
            self.meshcat.SetProperty(item, "visible", False)
        self.meshcat.SetCameraPose(
            np.asarray(cfg.camera.overview_eye, float),
            np.asarray(cfg.camera.overview_look_at, float),
        )

    def pose(self, t: float, state: WorldState) -> None:
        from tooluse_cli.bodies import kinematics as kin

        self.context.SetTime(float(t))
        self.scene.plant.SetPositions(self._plant, self.scene.arm, kin.clip_to_range(state.posture))
        self.scene.plant.SetFreeBodyPose(self._plant, self.scene.toy, state.toy.as_transform())
        self.visualizer.ForcedPublish(self._vis)


def write_html(cfg: Config, replay: Replay, path: Path) -> None:
    """The 3-D scene animated through the replay's states, as one HTML file (Meshcat's static
    page: its JavaScript and the recorded animation inline)."""
    view = Scene3D(cfg)
    view.visualizer.StartRecording(set_transforms_while_recording=False)
    for t, state in zip(replay.times, replay.states):
        view.pose(t, state)
    view.visualizer.StopRecording()
    view.visualizer.PublishRecording()
    path.write_text(view.meshcat.StaticHtml())


class Watching(Filming):
    """`--meshcat`: every trial runs here (as any executor would run it, so the numbers are the
    same) and is shown in the browser as it finishes, at `speed` times real time."""

    def __init__(self, cfg: Config, speed: float = 4.0):
        from tooluse_cli.sim.world import World

        super().__init__(World(cfg))
        self.view, self.period, self.speed = Scene3D(cfg), cfg.physics.record_period, speed

    @property
    def url(self) -> str:
        return self.view.meshcat.web_url()

    def map(self, fn, items) -> list:
        import time

        rollouts = super().map(fn, items)
        for states in self.calls.pop():
            for k, state in enumerate(states):
                self.view.pose(k * self.period, state)
                time.sleep(self.period / self.speed)
        return rollouts

    def imap_unordered(self, fn, items):
        yield from (fn(item) for item in items)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False


def write_gif(replay: Replay, path: Path, period_s: float, scale: int = 3) -> None:
    """The eye's view frame by frame, enlarged, with the outcome written under it."""
    import cv2
    from PIL import Image

    frames = []
    for t, frame in zip(replay.times, replay.frames):
        big = cv2.resize(frame, None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)
        band = np.full((28, big.shape[1], 3), 255, np.uint8)
        cv2.putText(
            band,
            f"t={t:.2f}s  {replay.outcome}",
            (6, 19),
            cv2.FONT_HERSHEY_SIMPLEX,
            0.45,
            (0, 0, 0),
            1,
            cv2.LINE_AA,
        )
        frames.append(Image.fromarray(np.vstack([big, band])))
    frames[0].save(
        path, save_all=True, append_images=frames[1:], duration=int(period_s * 1000), loop=0
    )
