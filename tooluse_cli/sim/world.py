"""The simulated world of one process: built once, reset between trials.

`World.run_trial` takes a 7 x T joint trajectory (clipped into Table I) and a start state, lets the
arm's PD actuators track it in the physics diagram, and returns what the rest of the model sees.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from pydrake.multibody.math import SpatialVelocity
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput, TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from tooluse_cli.bodies import kinematics as kin
from tooluse_cli.bodies.state import ToyPose, WorldState, condition_state
from tooluse_cli.config import Config
from tooluse_cli.errors import SimulationError
from tooluse_cli.sim.camera import Cameras
from tooluse_cli.sim.scene import add_scene


@dataclass(frozen=True)
class TrialImages:
    """RGB images (H x W x 3, uint8): the full view, and the change view without arm and rake.
    `after` is None when the trial was asked not to render it (run_trial's end_eye)."""

    before: np.ndarray
    after: np.ndarray | None
    change_before: np.ndarray
    change_after: np.ndarray


@dataclass(frozen=True)
class TrialOutcome:
    start: WorldState
    end: WorldState
    tip_path: np.ndarray  # (K, 3) blade-centre positions, sampled every record_period
    toy_path: np.ndarray  # (K, 3)
    images: TrialImages | None
    # With run_trial(..., frames=True): the state at every record_period, for replays.
    frames: list[WorldState] | None = None

    @property
    def toy_displacement(self) -> np.ndarray:
        return self.end.toy.xyz - self.start.toy.xyz


def robot_clearance(scene, root_context, state: WorldState) -> dict[str, float]:
    """Smallest signed distance (m) from the robot (hand, rake) to the toy and to the table when
    the diagram of `root_context` (built by `add_scene`) is put in `state`; negative = overlap."""
    plant = scene.plant
    pc = plant.GetMyMutableContextFromRoot(root_context)
    plant.SetPositions(pc, scene.arm, kin.clip_to_range(state.posture))
    plant.SetFreeBodyPose(pc, scene.toy, state.toy.as_transform())
    query = scene.scene_graph.get_query_output_port().Eval(
        scene.scene_graph.GetMyContextFromRoot(root_context)
    )
    toy = set(plant.GetCollisionGeometriesForBody(scene.toy))
    robot = set().union(
        *(
            plant.GetCollisionGeometriesForBody(plant.get_body(b))
            for instance in (scene.arm, scene.rake)
            for b in plant.GetBodyIndices(instance)
        )
    )
    out = {"toy": np.inf, "table": np.inf}
    for d in query.ComputeSignedDistancePairwiseClosestPoints(0.5):
        pair = {d.id_A, d.id_B}
        if pair & robot and not pair <= robot:
            key = "toy" if pair & toy else "table"
            out[key] = min(out[key], float(d.distance))
    return out


# A condition may put the tool against the toy (the infants' "toy attached" condition), not into
# it or the table: the physics would push them apart at the start of every trial.
MAX_START_OVERLAP = 0.0005


def check_conditions(cfg: Config) -> None:
    """UserError for a condition or hooked start the config changed or added whose robot starts
    inside the toy or the table (the defaults are checked by the tests)."""
    from tooluse_cli.config import default_conditions, default_hooked_starts, default_moved_starts
    from tooluse_cli.errors import UserError

    changed = [
        (group, n)
        for group, given, defaults in (
            ("conditions", cfg.conditions, default_conditions()),
            ("hooked_starts", cfg.hooked_starts, default_hooked_starts()),
            ("moved_starts", cfg.moved_starts, default_moved_starts()),
        )
        for n, c in given.items()
        if defaults.get(n) != c or cfg.scene.toy_shift
    ]
    if not changed:
        return
    builder = DiagramBuilder()
    scene = add_scene(builder, cfg, robot=True)
    context = builder.Build().CreateDefaultContext()
    for group, name in changed:
        gaps = robot_clearance(scene, context, condition_state(cfg, name))
        what = min(gaps, key=gaps.get)
        if gaps[what] < -MAX_START_OVERLAP:
            kind = "condition" if group == "conditions" else "hooked start"
            raise UserError(
                f"{kind} {name!r} starts with the robot {-gaps[what] * 1000:.1f} mm "
                f"inside the {what}: change {group}.{name}.posture_deg or toy_xy"
            )


class World:
    """One physics diagram and its render scenes. Not thread-safe; one per process."""

    def __init__(self, cfg: Config):
        self.cfg = cfg
        builder = DiagramBuilder()
        self.scene = add_scene(builder, cfg, robot=True)
        plant = self.scene.plant
        self._duration = cfg.trial.duration
        hold = np.tile(kin.Q_HOME[:, None], (1, 2))
        self._source = builder.AddSystem(
            TrajectorySource(
                self._desired(hold), output_derivative_order=1, zero_derivatives_beyond_limits=True
            )
        )
        builder.Connect(
            self._source.get_output_port(), plant.get_desired_state_input_port(self.scene.arm)
        )
        # The plant's state every record period, logged inside the step loop: the paths are
        # read from it after the trial rather than by stopping the simulator at each record
        # time from Python (the same states bit for bit; ~0.94x a trial's physics time).
        self._log = LogVectorOutput(
            plant.get_state_output_port(), builder, cfg.physics.record_period
        )
        self.diagram = builder.Build()
        self.simulator = Simulator(self.diagram)
        self.context = self.simulator.get_mutable_context()
        self._plant_context = plant.GetMyMutableContextFromRoot(self.context)
        self._default = self.diagram.CreateDefaultContext()
        self._recorded = plant.CreateDefaultContext()  # a logged state is put here to be read
        self.cameras = Cameras(cfg)

    # ------------------------------------------------------------------ states --
    def condition_state(self, name: str) -> WorldState:
        return condition_state(self.cfg, name)

    def tip_position(self, posture: np.ndarray) -> np.ndarray:
        """World position of the blade centre for a posture (forward kinematics)."""
        X = kin.rake_in_world(posture)
        return X[:3, :3] @ self.scene.tip_frame.GetFixedPoseInBodyFrame().translation() + X[:3, 3]

    # ------------------------------------------------------------------- trial --
    def _desired(self, q: np.ndarray) -> PiecewisePolynomial:
        t = np.linspace(0.0, self._duration, q.shape[1])
        zeros = np.zeros(7)
        return PiecewisePolynomial.CubicWithContinuousSecondDerivatives(t, q, zeros, zeros)

    def run_trial(
        self,
        trajectory: np.ndarray,
        start: WorldState,
        *,
        images: bool = True,
        frames: bool = False,
        end_eye: bool = True,
    ) -> TrialOutcome:
        """Track `trajectory` (7 x T, rad, spanning the trial's duration) from `start`; with
        `frames`, also keep the state at every record period (what a replay draws). With
        end_eye=False the eye's picture of the end is not rendered (a caller that shows
        another end: the arm's return after P and R, rollouts.rollout_of)."""
        q = np.asarray(trajectory, float)
        if q.ndim != 2 or q.shape[0] != 7 or q.shape[1] < 2:
            raise ValueError(f"trajectory must be 7 x T with T >= 2, got {q.shape}")
        try:
            return self._track(kin.clip_to_range(q), start, images, frames, end_eye)
        except RuntimeError as exc:
            if "non-finite" not in str(exc):
                raise
            raise SimulationError(
                f"the physics diverged (Drake: a non-finite pose) in a trial starting from posture "
                f"{np.round(np.rad2deg(start.posture), 1).tolist()} deg with the toy at "
                f"{np.round(start.toy.xyz, 4).tolist()} m; finished results stay in the store; "
                f"a smaller physics.time_step may avoid it"
            ) from None

    def _track(
        self,
        q: np.ndarray,
        start: WorldState,
        images: bool,
        frames: bool = False,
        end_eye: bool = True,
    ) -> TrialOutcome:
        plant, pc = self.scene.plant, self._plant_context
        self.context.SetTimeStateAndParametersFrom(self._default)
        self._source.UpdateTrajectory(self._desired(q))
        plant.SetPositions(pc, self.scene.arm, kin.clip_to_range(start.posture))
        plant.SetVelocities(pc, self.scene.arm, np.zeros(7))
        plant.SetFreeBodyPose(pc, self.scene.toy, start.toy.as_transform())
        plant.SetFreeBodySpatialVelocity(pc, self.scene.toy, SpatialVelocity.Zero())
        before = self._pictures(start) if images else None
        self._log.FindMutableLog(self.context).Clear()
        self.simulator.Initialize()  # logs the start
        self.simulator.AdvanceTo(self._duration)
        tips, toys, states = self._paths(frames)
        end = self.current_state()
        imgs = None
        if images:
            eye = self.cameras.eye(end) if end_eye else None
            imgs = TrialImages(before[0], eye, before[1], self.cameras.change(end))
        return TrialOutcome(start, end, tips, toys, imgs, states)

    def _paths(self, frames: bool) -> tuple[np.ndarray, np.ndarray, list[WorldState] | None]:
        """The tool-tip and toy paths of the trial just run, from the logged states (every
        record period from the start); with `frames`, those states too."""
        plant, pc = self.scene.plant, self._recorded
        logged = self._log.FindLog(self.context).data()[: plant.num_positions()]
        tips, toys, states = [], [], []
        for q in logged.T:
            plant.SetPositions(pc, q)
            tips.append(self.scene.tip_frame.CalcPoseInWorld(pc).translation())
            toys.append(plant.EvalBodyPoseInWorld(pc, self.scene.toy).translation())
            if frames:
                states.append(self._state_in(pc))
        return np.array(tips), np.array(toys), states if frames else None

    def clearance(self, state: WorldState) -> dict[str, float]:
        """Smallest signed distance (m) from the robot (hand, rake) to the toy and to the table
        in `state`; negative = they overlap."""
        self.context.SetTimeStateAndParametersFrom(self._default)
        return robot_clearance(self.scene, self.context, state)

    def current_state(self) -> WorldState:
        return self._state_in(self._plant_context)

    def _state_in(self, pc) -> WorldState:
        """The WorldState a plant context holds."""
        plant = self.scene.plant
        X = plant.EvalBodyPoseInWorld(pc, self.scene.toy)
        toy = ToyPose(X.translation().copy(), X.rotation().ToQuaternion().wxyz())
        return WorldState(plant.GetPositions(pc, self.scene.arm).copy(), toy)

    def _pictures(self, state: WorldState) -> tuple[np.ndarray, np.ndarray]:
        return self.cameras.eye(state), self.cameras.change(state)
