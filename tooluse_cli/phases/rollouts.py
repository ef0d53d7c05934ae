"""Running one DMP from one state in a worker's World, summarised for the learners.

The summary is what the rest of the model may know: what the camera saw (change observation,
abstraction images) plus the experimenter's ground truth for the extrinsic rewards (toy and
tool-tip positions, for R and P)."""

from __future__ import annotations

import dataclasses
import zlib
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from tooluse_cli.bodies.tool import footprint_gap
from tooluse_cli.errors import SimulationError
from tooluse_cli.executors import worker_world
from tooluse_cli.mind.tasks import EXTRINSIC
from tooluse_cli.motor import DMP, parameters_at

if TYPE_CHECKING:
    from tooluse_cli.bodies.state import WorldState
    from tooluse_cli.perception.change import ChangeObservation


@dataclass(frozen=True)
class Rollout:
    """What one action did."""

    start: WorldState
    end: WorldState
    change: ChangeObservation
    image_before: np.ndarray  # abstraction (2, rows, cols)
    image_after: np.ndarray
    tip_path: np.ndarray  # (K, 3)
    tip_end: np.ndarray  # (3,)
    diverged: bool = False  # the physics diverged: the action was void (run_dmp)
    # How far the tool ended from the toy (m), as `learning.event.gap` measures it: what a
    # directional event skill must close (mind/tasks.EventTask).
    tool_gap: float = float("inf")

    @property
    def toy_displacement(self) -> np.ndarray:
        return self.end.toy.xyz - self.start.toy.xyz


def dmp_of(cfg) -> DMP:
    return DMP(n_basis=cfg.learning.dmp.n_basis, samples=cfg.learning.dmp.samples)


def param_sigma(learning, weight: float, goal: float) -> np.ndarray:
    """Per-parameter standard deviations for theta = [weights, goal]."""
    return np.r_[np.full(7 * learning.dmp.n_basis, weight), np.full(7, goal)]


def with_motor_noise(theta: np.ndarray, rng: np.random.Generator, learning) -> np.ndarray:
    """theta perturbed by the infant's motor noise (the same in free play and the lab)."""
    return theta + rng.normal(0, 1, theta.shape) * param_sigma(
        learning, learning.motor_noise.weight, learning.motor_noise.goal
    )


def name_code(name: str) -> int:
    """A stable number for a name (random streams are keyed by it, not by position)."""
    return zlib.crc32(name.encode())


def skill_job(
    name: str,
    parameters,
    start,
    home: np.ndarray,
    rng: np.random.Generator,
    learning,
    noise: bool = True,
    after: str | None = None,
) -> tuple:
    """The run_dmp job of one execution of skill `name` from `start`, a state skill `after` left
    (None: an initial condition), with the infant's motor noise (none with noise=False); after P
    and R the arm returns to `home` (the condition's posture), as in the lab. `parameters`: a
    theta, or gated primitives (the one for `start` and `after`)."""
    back = home if name in EXTRINSIC else None
    theta = parameters_at(parameters, start.posture, after)
    theta = with_motor_noise(theta, rng, learning) if noise else theta
    return theta, start, back


def repeated_jobs(
    name: str,
    theta,
    states: dict,
    runs: int,
    key: tuple,
    learning,
    which: dict[str, range] | None = None,
) -> list:
    """`runs` noisy executions of skill `name` from each of `states` {condition: WorldState},
    condition by condition. Run k from the i-th condition draws its noise from its own stream
    (*key, i, k), so a rate does not depend on the workers or on the other runs, nor on how
    many of them are made: `which` {condition: run indices} makes only those (a curtailed
    check, free_play.competence)."""
    which = which if which is not None else {c: range(runs) for c in states}
    return [
        skill_job(name, theta, st, st.posture, np.random.default_rng([*key, i, k]), learning)
        for i, (c, st) in enumerate(states.items())
        for k in which.get(c, ())
    ]


def success_by_condition(
    task, rollouts: list, conditions: list[str], runs: int
) -> dict[str, float]:
    """{condition: share of its `runs` rollouts (laid out as repeated_jobs makes them) in which
    `task` succeeded}."""
    hits = np.array([bool(task.success(r)) for r in rollouts]).reshape(len(conditions), runs)
    return {c: float(h.mean()) for c, h in zip(conditions, hits)}


def run_dmp(job) -> Rollout:
    """job = (theta, start WorldState, return_to). Runs in an executor worker. With a posture
    in return_to (after P and R: the condition's) the arm goes back there and the toy stays:
    `end` and the after-image are of that state."""
    return run_job(worker_world(), job)[0]


def run_job(world, job, frames: bool = False) -> tuple[Rollout, list | None]:
    """run_dmp's work in a given World; with `frames`, also the state at every record period
    (what a replay shows). -> (rollout, states or None)"""
    theta, start, return_to = job
    # After a return the eye's after-picture is of the returned arm (rollout_of), not rendered
    # at the acted end.
    shown = dict(frames=frames, end_eye=return_to is None)
    try:
        out = world.run_trial(dmp_of(world.cfg).rollout(theta, start.posture), start, **shown)
    except SimulationError:
        # A contact the physics step could not resolve (about one trial in tens of thousands).
        # The action is void: the arm holds still for the trial, nothing happens, and the
        # rollout says so, so that learners count it instead of a run ending on it.
        hold = np.tile(np.asarray(start.posture, float)[:, None], (1, 2))
        out = world.run_trial(hold, start, **shown)
        return dataclasses.replace(rollout_of(world, out, return_to), diverged=True), out.frames
    return rollout_of(world, out, return_to), out.frames


def rollout_of(world, out, return_to=None) -> Rollout:
    """The Rollout of one trial's outcome in `world` (see run_dmp for return_to)."""
    from tooluse_cli.perception.change import observe_change  # OpenCV: in the workers only
    from tooluse_cli.perception.filters import abstraction

    cfg = world.cfg
    acted = out.end  # where the action left the arm, before any return
    if return_to is not None:
        end = type(out.end)(np.asarray(return_to, float), out.end.toy)
        out = type(out)(
            out.start,
            end,
            out.tip_path,
            out.toy_path,
            type(out.images)(
                out.images.before,
                world.cameras.eye(end),
                out.images.change_before,
                out.images.change_after,
            ),
        )
    change = observe_change(
        out.images.change_before,
        out.images.change_after,
        cfg.perception,
        cfg.camera,
        world.scene.toy_height,
        out.images.after,
    )
    return Rollout(
        out.start,
        out.end,
        change,
        abstraction(out.images.before, out.images.change_before, cfg.perception),
        abstraction(out.images.after, out.images.change_after, cfg.perception),
        out.tip_path,
        out.tip_path[-1],
        tool_gap=change.tool_gap
        if cfg.learning.event.gap == "eye"
        else footprint_gap(acted.posture, acted.toy.xyz),
    )
