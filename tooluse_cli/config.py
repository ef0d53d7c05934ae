"""The one typed configuration schema, its named profiles and `--set key=value` overrides.

Precedence: schema defaults < profile < config file (TOML) < --set overrides. Every section
forbids unknown keys, so a misspelt setting is an error that names it, never silently ignored.
"""

from __future__ import annotations

import tomllib
from importlib import resources
from pathlib import Path
from types import UnionType
from typing import Annotated, Any, Literal, Optional, Union, get_args, get_origin

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator, model_validator

from tooluse_cli.bodies import kinematics as kin
from tooluse_cli.errors import ConfigError, read_user_text

# Every number is finite (`allow_inf_nan=False` below) and bounded: a value far outside what
# the model can use is refused at load time, before any work, not met as a crash or a hang later.
Metres = Annotated[float, Field(ge=-10, le=10)]  # a position in the world frame
Vec2 = tuple[Metres, Metres]
# The toy's start in every condition (m): at the far edge of the blade's reach on the table.
TOY_START = (0.555, -0.26)
Vec3 = tuple[Metres, Metres, Metres]
Joints = tuple[float, float, float, float, float, float, float]
Positive = Annotated[float, Field(gt=0, le=1e6)]
NonNegative = Annotated[float, Field(ge=0, le=1e6)]
Sigma = Annotated[float, Field(gt=0, le=10)]  # a noise or kernel width (rad or image units)
Fraction = Annotated[float, Field(ge=0, le=1)]  # a success rate or a share
Count = Annotated[int, Field(ge=1, le=1000)]


def _wrong_kind(annotation, value) -> str | None:
    """Why `value` is not of the kind `annotation` asks, where pydantic would coerce it: a
    boolean or a string for a number, anything but true or false for a switch; None if fine."""
    origin, args = get_origin(annotation), get_args(annotation)
    if origin is Annotated:
        return _wrong_kind(args[0], value)
    if origin in (Union, UnionType):
        if value is None and type(None) in args:
            return None
        reasons = [_wrong_kind(a, value) for a in args if a is not type(None)]
        return None if None in reasons else reasons[0]
    if annotation is bool:
        return None if isinstance(value, bool) else "expected true or false"
    if annotation in (int, float):
        return "expected a number" if isinstance(value, (bool, str)) else None
    if origin is tuple and isinstance(value, (list, tuple)):
        kinds = [args[0]] * len(value) if len(args) == 2 and args[1] is Ellipsis else args
        return next((r for a, v in zip(kinds, value) if (r := _wrong_kind(a, v))), None)
    return None


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @field_validator("*", mode="before")
    @classmethod
    def _kind_as_declared(cls, value, info):
        """No silent coercion: `true` is not a count, "yes" is not a switch, "3" not a number."""
        reason = _wrong_kind(cls.model_fields[info.field_name].annotation, value)
        if reason is not None:
            raise ValueError(reason)
        return value


class PhysicsConfig(_Section):
    time_step: Annotated[float, Field(gt=0, le=0.02)] = 0.02
    contact_model: Literal["point", "hydroelastic"] = "point"
    discrete_solver: Literal["lagged", "sap", "similar"] = "lagged"
    # Plant PD gains per joint (N m/rad, N m s/rad): ~10 Hz tracking for the inertia each moves.
    kp: tuple[Positive, Positive, Positive, Positive, Positive, Positive, Positive] = (
        200.0,
        200.0,
        100.0,
        60.0,
        20.0,
        20.0,
        20.0,
    )
    kd: tuple[
        NonNegative, NonNegative, NonNegative, NonNegative, NonNegative, NonNegative, NonNegative
    ] = (6.0, 6.0, 3.0, 2.0, 0.6, 0.6, 0.6)  # Drake aborts on negative gains
    # How often the tool-tip and toy paths are sampled during a trial (s).
    record_period: Annotated[float, Field(gt=0, le=1.0)] = 0.05


class CameraConfig(_Section):
    """The right-eye camera. iCub's simulator uses 320x240 with fx = fy = 257.34; smaller renders
    keep that field of view."""

    width: Annotated[int, Field(ge=16, le=1280)] = 160
    height: Annotated[int, Field(ge=12, le=960)] = 120
    fx_at_320: Annotated[float, Field(gt=0, le=10_000)] = 257.34
    eye: Vec3 = (0.07, -0.034, 0.47)
    look_at: Vec3 = (0.50, -0.29, 0.0)
    overview_width: Annotated[int, Field(ge=64, le=2048)] = 640
    overview_height: Annotated[int, Field(ge=48, le=1536)] = 480
    overview_eye: Vec3 = (0.95, 0.30, 0.55)
    overview_look_at: Vec3 = (0.30, -0.25, 0.05)

    @model_validator(mode="after")
    def _cameras_look_somewhere(self):
        for eye, target, name in (
            (self.eye, self.look_at, "eye"),
            (self.overview_eye, self.overview_look_at, "overview_eye"),
        ):
            d = np.subtract(target, eye)
            if np.linalg.norm(d) < 0.01:
                raise ValueError(f"`camera.{name}` sits on the point it looks at")
            if np.linalg.norm(d[:2]) < 1e-3 * np.linalg.norm(d):
                raise ValueError(f"`camera.{name}` looks straight up or down: its image has no up")
        return self


class SceneConfig(_Section):
    # South of the toy (R = pull it towards you): its north edge (x = 0.495) 6 cm short of the toy's
    # start, so that no push an event skill is shaped for brings the toy in (docs/model.md, the
    # two-step structure), and inside the blade's reach at table height (x >= 0.47), so P can bring
    # the tip in.
    area_centre: Vec2 = (0.445, -0.27)
    area_size: Annotated[float, Field(gt=0.02, le=0.4)] = 0.10
    # The toy's start moved by (dx, dy) m in every condition and hooked start, the arm's
    # postures as they are (a sensitivity question: `tooluse sweep --vary scene.toy_shift=...`).
    # Unset: where each condition puts it.
    toy_shift: Optional[Vec2] = None


class HsvRange(_Section):
    """OpenCV HSV bounds (H 0-179, S and V 0-255); hue may wrap (lower > upper)."""

    hue: tuple[Annotated[int, Field(ge=0, le=179)], Annotated[int, Field(ge=0, le=179)]]
    saturation_min: Annotated[int, Field(ge=0, le=255)] = 120
    value_min: Annotated[int, Field(ge=0, le=255)] = 40


class PerceptionConfig(_Section):
    toy: HsvRange = HsvRange(hue=(170, 8))
    tip: HsvRange = HsvRange(hue=(45, 75))
    area: HsvRange = HsvRange(hue=(105, 130))
    # The abstraction: each mask downsampled to this grid (rows, cols).
    abstraction_shape: tuple[
        Annotated[int, Field(ge=2, le=240)], Annotated[int, Field(ge=2, le=320)]
    ] = (24, 32)
    # Which view the abstraction's toy channel is filtered from: "change" (arm and rake out of
    # the scene: the toy unoccluded) or "eye" (as the eye sees it, hidden parts and all).
    toy_view: Literal["change", "eye"] = "change"
    # Change distance (Euclidean, on toy masks in [0, 1]) above which the world "changed".
    change_threshold: Annotated[float, Field(gt=0, le=1000)] = 4.0
    # Toy shift on the table (m) below which a change is a jerk on the spot (T).
    jerk_shift: Annotated[float, Field(gt=0, le=1)] = 0.015


class ConditionConfig(_Section):
    """An initial condition: arm posture (degrees, Table I order) and toy position on the table."""

    posture_deg: Joints
    toy_xy: Vec2

    @field_validator("posture_deg")
    @classmethod
    def _inside_table_i(cls, v: Joints) -> Joints:
        for i, (x, lo, hi) in enumerate(zip(v, kin.TABLE_I_MIN_DEG, kin.TABLE_I_MAX_DEG)):
            if not lo <= x <= hi:
                raise ValueError(f"J{i + 1} = {x} deg is outside Table I [{lo:g}, {hi:g}]")
        return v


def default_conditions() -> dict[str, ConditionConfig]:
    """Paper Fig. 3. Postures solved by inverse kinematics (`sim.scripted.solve_posture`) for the
    blade-centre targets in `sim.scripted.CONDITION_BLADE`: `close` hooked 6 mm behind (north
    of) the toy's far edge, 2.3 cm up, clear of toy and table; `far_near_above` 9 cm above the
    toy's near half; `far_above` 11 cm away towards the robot's right, raised; `far_side` 13 cm
    to the left, beyond the toy's far edge, 10 cm up. The toy lies at the same place in all
    four, as in the paper's Fig. 5: at the far edge of where the blade reaches the table (its
    centre reaches x = 0.595 m there), so that it must travel 6 cm to enter the area."""
    toy = TOY_START
    postures = {
        "close": (-46.7, 33.4, 28.0, 22.0, 12.4, -2.6, -0.9),
        "far_near_above": (-12.7, 31.5, 33.5, 36.7, 7.5, -48.5, -19.4),
        "far_above": (-1.2, 32.9, 25.1, 35.5, 13.8, -56.2, -20.0),
        "far_side": (-25.7, 30.0, 40.0, 51.4, 0.7, -27.0, -7.5),
    }
    return {name: ConditionConfig(posture_deg=q, toy_xy=toy) for name, q in postures.items()}


# R's hooked starts: how far a hooking skill has pushed the toy from its start (m): 2 cm south,
# 3 cm south and 1.5 cm either way, 4 cm west, 2.5 cm south (with the blade raised).
HOOKED_TOY_OFFSETS = {
    "south_2": (-0.02, 0.0),
    "south_3_left": (-0.03, 0.015),
    "south_3_right": (-0.03, -0.015),
    "left_4": (-0.005, 0.04),
    "raised": (-0.025, 0.0),
}


def default_hooked_starts() -> dict[str, ConditionConfig]:
    """States like those a hooking skill leaves (the toy pushed a few cm, the blade behind it),
    from which R practises besides `close` (docs/model.md, R's hooked starts: R retrieves whatever
    is at the tool, wherever a hooking skill leaves it). Postures solved by inverse kinematics for
    the blade targets `sim.scripted.HOOKED_BLADE` (relative to the toy)."""
    postures = {
        "south_2": (-32.9, 43.0, 27.9, 27.0, 11.2, 0.0, -17.7),
        "south_3_left": (-26.5, 46.3, 28.3, 33.6, 10.4, 0.0, -20.0),
        "south_3_right": (-29.6, 45.9, 27.7, 28.7, 10.9, 0.0, -20.0),
        "left_4": (-38.3, 37.4, 28.5, 26.9, 11.5, 0.0, -11.3),
        "raised": (-30.4, 45.9, 27.2, 30.5, 10.5, 0.0, -20.0),
    }
    return {
        name: ConditionConfig(
            posture_deg=q,
            toy_xy=(
                TOY_START[0] + HOOKED_TOY_OFFSETS[name][0],
                TOY_START[1] + HOOKED_TOY_OFFSETS[name][1],
            ),
        )
        for name, q in postures.items()
    }


def default_moved_starts() -> dict[str, ConditionConfig]:
    """States like those an event skill leaves from `close`: the toy pushed 2 or 4 cm north,
    west or east with the tool at it (S's are the hooked starts), from which R is measured
    (benchmarks/retrieve_probe.py, hook_ends.py; docs/model.md, R and P). Solved by
    `sim.scripted.solve_moved_starts` (scripted pushes from `close`, the blade backed off 4 mm)."""
    solved = {
        "n_2": ((-11.6, 30.6, 27.6, 39.9, 16.9, -35.7, -13.6), (0.573, -0.263)),
        "n_4": ((-19.2, 30.1, 28.1, 36.9, 16.3, -29.5, -10.3), (0.594, -0.256)),
        "w_2": ((-28.4, 47.3, 26.7, 31.6, 9.9, -1.2, -12.9), (0.553, -0.236)),
        "w_4": ((-27.2, 46.9, 27.2, 32.7, 9.6, -1.7, -14.7), (0.549, -0.22)),
        "e_2": ((-15.1, 53.4, 31.1, 53.8, 7.6, -1.0, -13.9), (0.554, -0.283)),
        "e_4": ((-15.3, 53.9, 30.8, 52.8, 7.7, -1.4, -12.9), (0.554, -0.302)),
    }
    return {name: ConditionConfig(posture_deg=q, toy_xy=toy) for name, (q, toy) in solved.items()}


class DmpConfig(_Section):
    """The motor primitive (docs/model.md, Motor skills)."""

    # Gaussian basis functions per joint.
    n_basis: Annotated[int, Field(ge=2, le=50)] = 10
    # Samples of the desired joint path over the trial.
    samples: Annotated[int, Field(ge=11, le=1001)] = 101


class ExploreConfig(_Section):
    """Exploration: random DMPs babbling around the condition's posture."""

    # Exploratory actions per infant (always all of them: free play stays separable).
    trials: Annotated[int, Field(ge=0, le=100_000)] = 600
    # Weights ~ N(0, weight_sigma); goal = the condition's posture + N(0, goal_sigma) rad.
    weight_sigma: Sigma = 0.5
    goal_sigma: Sigma = 0.4
    # Exploratory actions run side by side on the executor.
    batch: Annotated[int, Field(ge=1, le=256)] = 8


class FocusConfig(_Section):
    """Focusing on a novel IM event: where its skill's PI^BB starts and practises."""

    # The event's occurrences before the infant focuses on it (1: at its first, as the paper).
    starts: Count = 1
    # A primitive's sample runs once from its posture, and this many times more where an action
    # produced the event from that posture.
    repeats: Annotated[int, Field(ge=0, le=50)] = 2
    # An event skill is gated primitives, one DMP per initial posture (the paper's Fig. 5: "four
    # sets of trajectories related to different initial postures"), focused posture by posture:
    # an event produced from a condition makes the infant focus on that condition's primitive,
    # from every action that produced the event (its own posture's first), until it is competent
    # or out of refocuses; a posture it was never produced from is learned after exploration
    # from the others' actions (docs/model.md, Free play).


class CompetenceConfig(_Section):
    """Competence-based inhibition: after a focus the skill is checked; the event stays novel
    (and refocuses at its next occurrence) until the check reaches the threshold or the
    refocuses run out (docs/model.md, Free play)."""

    # Further focuses at most (0: inhibited after the first, no check run).
    refocus_limit: Annotated[int, Field(ge=0, le=100)] = 1
    # Noisy check runs per condition, and the rounds they run in (a condition stops once the
    # threshold is settled for it; 1: all at once).
    runs: Count = 20
    rounds: Count = 4
    # The success rate (of `over`) at which the event is inhibited.
    threshold: Annotated[float, Field(gt=0, le=1)] = 0.8
    # Whose rate: the best condition's ("best"), the best far condition's ("far") or the
    # worst far condition's ("every_far": each far posture must be competent).
    over: Literal["best", "far", "every_far"] = "far"

    @property
    def check_rounds(self) -> int:
        """The check's rounds: at most one per run."""
        return min(self.rounds, self.runs)


class SearchConfig(_Section):
    """How a skill's parameters are searched (docs/model.md, Motor skills): an optimiser asks
    `samples` parameter vectors per update, each run from every practice start with motor
    noise, for `updates` updates."""

    # The skill optimiser, by name: "pibb" (PI^BB), "random" (random search around the best),
    # or one a plugin provides (`tooluse plugins`; docs/plugins.md).
    optimiser: str = "pibb"
    samples: Annotated[int, Field(ge=2, le=256)] = 8
    updates: Annotated[int, Field(ge=0, le=500)] = 40
    # Exploration noise: per-parameter sigma on weights and on the goal (rad), decayed by
    # `decay` per update.
    weight_sigma: Sigma = 0.25
    goal_sigma: Sigma = 0.15
    decay: Annotated[float, Field(gt=0, le=1)] = 0.9
    # Common random numbers: the samples of one update see the same motor-noise draws (one per
    # practice run), so the optimiser ranks parameters, not noise.
    common_noise: bool = True
    # An event skill's focus searches a subspace: per joint, this many smooth shape directions
    # over the DMP's weights (Chebyshev polynomials over the basis index, 1: a constant offset,
    # 2: and a tilt, ...) plus the goal, around the start, which the subspace keeps exactly (its
    # origin); the sigmas are per direction. 0: every parameter (7 x n_basis weights and the
    # goal). R and P, with `learning.extrinsic.updates`, search every parameter.
    shape_directions: Annotated[int, Field(ge=0, le=50)] = 2
    # An event primitive is learned as PI^BB's authors run it (docs/model.md, Motor skills): the
    # optimiser's mean is the first sample of every update (the incumbent); a sample moves the
    # blade `blade_cm` rms over the path (cm, from the kinematics), not the sigmas above.
    blade_cm: Annotated[float, Field(gt=0, le=50)] = 1.5
    # Discovery, where the chosen start's own practice runs have not produced the event: first
    # demonstrations (the event's primitives from conditions where it was produced, each reached
    # from this posture in one movement, motor/blade.py), then up to `discover_updates` updates
    # of the wide search (the sigmas above), until its mean produces the event in
    # `discover_share` of a check's runs. A primitive whose discovery found nothing keeps its
    # start (on seeds 0-9's S and W, none of 30 refinements after a failed discovery reached 0.8).
    discover_updates: Annotated[int, Field(ge=0, le=500)] = 10
    discover_share: Annotated[float, Field(gt=0, le=1)] = 0.2
    # The budget a primitive needs: its mean is run `check_runs` times from its condition on
    # fresh noise every `check_every` updates (the curve of the mean), a check reaching
    # `learning.competence.threshold` confirmed on as many fresh runs more; the search stops once
    # the pooled share reaches the threshold, once `check_patience` checks in a row have not
    # beaten its best, once no sample has produced the event for `stale` updates, or after
    # `updates`.
    check_every: Annotated[int, Field(ge=1, le=500)] = 2
    check_runs: Annotated[int, Field(ge=1, le=100)] = 10
    check_patience: Annotated[int, Field(ge=1, le=500)] = 8
    stale: Annotated[int, Field(ge=1, le=500)] = 10


class PibbConfig(_Section):
    """PI^BB's own setting (Stulp & Sigaud 2012)."""

    # Eliteness: weights exp(-h (J - min) / (max - min)).
    h: Annotated[float, Field(gt=0, le=1000)] = 10.0


class FinalConfig(_Section):
    """The skill kept after the search: the `candidates` cheapest evaluated parameter vectors
    and the optimiser's mean, each run `repeats` more times from every practice start; the
    cheapest on those fresh runs (0 candidates: the cheapest evaluated, on its one noisy run)."""

    candidates: Annotated[int, Field(ge=0, le=100)] = 1
    repeats: Annotated[int, Field(ge=1, le=100)] = 2


class EventConfig(_Section):
    """What an event skill's cost asks (mind/tasks.py; docs/model.md, Costs)."""

    # The toy's shift along the event's direction counts up to this (m): a push, not a
    # retrieval (the toy must travel 6 cm to the area).
    shaping_cap: Annotated[float, Field(gt=0, le=0.2)] = 0.025
    # A run moving the toy further than this (m, as the eye sees it) costs `push_penalty` per
    # metre beyond it, whatever its event; a directional event beyond it fails.
    push_limit: Annotated[float, Field(gt=0, le=0.2)] = 0.05
    push_penalty: Annotated[float, Field(ge=0, le=100)] = 1.0
    # A directional event (N, E, W, S) needs the tool within this of the toy at the end (m):
    # it moves the toy with the tool.
    tool_margin: Annotated[float, Field(gt=0, le=0.2)] = 0.015
    # How that gap is measured: between the blade's footprint on the table (from the arm's
    # posture) and the toy's ("footprint", bodies/tool.py), or between the tip's and the toy's
    # masks as the eye sees them, back-projected at the toy's mid height ("eye").
    gap: Literal["footprint", "eye"] = "footprint"
    # A directional skill's cost counts the gap beyond the margin (up to `gap_cap`, m) whether
    # or not the event fired, a slope towards ending at the toy from every condition (true); or
    # the gap only undoes a push's shaping (false).
    gap_shaping: bool = True
    gap_cap: Annotated[float, Field(gt=0, le=1)] = 0.03
    # A directional push fires its event only when the blade ends behind the toy's centre along
    # the push (S: north of it): moving the toy with the tool (docs/model.md, Costs).
    push_side: bool = True
    # With push_side, the toy's centre must also end within this distance of the blade's
    # centre across the push (m): moved by the blade's middle, not at its end, where a drag
    # loses it (unset: anywhere along the blade).
    push_span: Optional[Annotated[float, Field(gt=0, le=0.2)]] = None
    # The events whose skill must end with the tool at the toy (within `tool_margin`, the toy
    # moved at most `push_limit`, with the gap's shaping): unset, those whose detector moves
    # the toy (N, E, W, S); naming T too makes T's strike end at the toy, where R can take the
    # toy on (docs/model.md, Costs).
    holding: Optional[list[Annotated[str, Field(min_length=1)]]] = None


class ExtrinsicConfig(_Section):
    """R and P, learned after exploration on the experimenter's reward."""

    # PI^BB updates, and samples per update (unset: `search.samples`).
    updates: Annotated[int, Field(ge=0, le=500)] = 20
    samples: Optional[Annotated[int, Field(ge=2, le=256)]] = None
    # PI^BB starts from the best of this many of the best exploratory actions under its cost.
    starts: Count = 5
    # R after each event skill X: learned as an event primitive from R's hooked primitive, on
    # the ends of X's kept primitives' competence checks that leave the toy at the tool tip
    # (the tip behind the toy along R's pull, north of it, within `tip_span` across and
    # `tip_gap` of it, m), `after_runs` of them drawn for every sample of an update, for at
    # most `after_updates` updates (0: R's base alone runs after every skill; docs/model.md).
    after_updates: Annotated[int, Field(ge=0, le=500)] = 20
    after_runs: Annotated[int, Field(ge=1, le=100)] = 3
    tip_gap: Annotated[float, Field(gt=0, le=0.2)] = 0.015
    tip_span: Annotated[float, Field(gt=0, le=0.2)] = 0.03


class PracticeConfig(_Section):
    """How practice runs are made."""

    # Every practice run with the infant's motor noise (skills come out robust to it).
    noise: bool = True
    # A skill practised from one start runs each sample this many times.
    single_condition_repeats: Annotated[int, Field(ge=1, le=100)] = 3


class MotorNoiseConfig(_Section):
    """The infant's motor noise: theta + N(0, sigma) on the DMP weights and on the goal (rad),
    in the executions that train affordances and forward models, in practice and in the lab."""

    # A third of the first, uncalibrated setting (0.05, 0.03: about 2.3 cm of blade across and
    # in height at the far postures, against a 1.5 cm event margin): with gated event skills W
    # competent from a far posture in 8 of 10 infants against 3, S in 5 either way
    # (docs/model.md, Motor skills).
    weight: Annotated[float, Field(ge=0, le=10)] = 0.017
    goal: Annotated[float, Field(ge=0, le=10)] = 0.01


class AffordanceConfig(_Section):
    """Affordances and forward models: one Gaussian-kernel regressor on the abstraction."""

    # Noisy executions of every skill from every condition that train them.
    repeats: Annotated[int, Field(ge=1, le=100)] = 3
    # A skill is afforded in an image when its affordance exceeds this.
    threshold: Annotated[float, Field(gt=0, lt=1)] = 0.5
    # Kernel width (Euclidean distance of the (2, 24, 32) images; conditions lie 1.9-2.3 apart).
    kernel_bandwidth: Annotated[float, Field(gt=0, le=1000)] = 0.5


class PullConfig(_Section):
    """P brings the tool tip into the area "without the object", by a pull."""

    # The toy moves less than this (m).
    toy_tolerance: Annotated[float, Field(gt=0, le=1)] = 0.01
    # The tip rises at most this above where it started (m).
    max_lift: Annotated[float, Field(gt=0, le=1)] = 0.03
    # ... and strays at most this from the straight line between where it started and ended
    # (m): below the 7.5 cm a blade hooked behind the toy must stray to pass it.
    max_detour: Annotated[float, Field(gt=0, le=1)] = 0.06


class LearningConfig(_Section):
    """Free play: exploration, PI^BB, affordances and forward models (docs/model.md), one
    table a part (`[learning.search]`, `--set learning.search.samples=4`)."""

    dmp: DmpConfig = DmpConfig()
    explore: ExploreConfig = ExploreConfig()
    focus: FocusConfig = FocusConfig()
    competence: CompetenceConfig = CompetenceConfig()
    search: SearchConfig = SearchConfig()
    pibb: PibbConfig = PibbConfig()
    final: FinalConfig = FinalConfig()
    event: EventConfig = EventConfig()
    extrinsic: ExtrinsicConfig = ExtrinsicConfig()
    practice: PracticeConfig = PracticeConfig()
    motor_noise: MotorNoiseConfig = MotorNoiseConfig()
    affordance: AffordanceConfig = AffordanceConfig()
    pull: PullConfig = PullConfig()

    @model_validator(mode="after")
    def _directions_fit_the_dmp(self):
        k = self.search.shape_directions
        if k > self.dmp.n_basis:
            raise ConfigError(
                f"config: `learning.search.shape_directions` ({k}) exceeds the DMP's bases "
                f"per joint (`learning.dmp.n_basis` {self.dmp.n_basis})"
            )
        return self


# Settings retired with the variants they switched (CHANGELOG.md, "the model is the defaults"),
# each with the value it had in the model that kept running: a config that still sets one is
# told so, and the library key still counts the value (store.py), so the libraries learned
# before keep their keys.
RETIRED: dict[str, Any] = {
    "learning.focus.gated": True,
    "learning.focus.per_posture": True,
    "learning.focus.foreign_starts": True,
    "learning.search.incumbent": True,
    "learning.search.discover_demo": True,
    "learning.search.refine_unfound": False,
    "learning.search.check_confirm": True,
    "learning.search.check_stops": None,
    "learning.search.patience": None,
    "learning.pibb.weighting": None,
    "learning.pibb.discover_weighting": None,
    "learning.extrinsic.as_primitives": None,
    "learning.extrinsic.blade_cm": None,
    "learning.extrinsic.common_noise": None,
    "learning.retrieve.from_hooked": True,
    "learning.retrieve.gated": True,
    "learning.retrieve.hooked_per_update": None,
    "learning.retrieve.close_weight": 4,
    "learning.retrieve.moved_per_update": 0,
    "learning.retrieve.moved_with": "moved",
    "learning.retrieve.moved_from": None,
    "learning.retrieve.moved_updates": None,
    "learning.retrieve.view_radius": None,
}


class PlanningConfig(_Section):
    """Planning in imagination (plugins/tooluse_planning; docs/model.md, The lab)."""

    # What a forward model imagines: one of the outcomes it was trained on, drawn by its kernel
    # weight ("sample", Dyna's sample model: an imagined chain works as often as it did in what
    # the infant saw), or their kernel-weighted blend ("blend", which the goal test can pass
    # where no outcome did).
    model: Literal["sample", "blend"] = "sample"
    # Imagined sequences choose by the lab's softmax with this weight on Q (unset: the test's
    # `lab.beta_q`): exploration in imagination apart from the test's.
    beta_q: Optional[Annotated[float, Field(ge=0, le=1000)]] = None
    # Q's step size in imagination: lab.alpha / (1 + alpha_decay * n), n the updates the
    # skill's Q has had (0: constant).
    alpha_decay: Annotated[float, Field(ge=0, le=1000)] = 0.0


class LabConfig(_Section):
    """The lab test (docs/model.md): sequences, action selection, Q-learning."""

    max_actions: Annotated[int, Field(ge=1, le=20)] = 5
    tests: Count = 10
    # Softmax preferences: beta_affordance * affordance + beta_q * Q over the afforded skills.
    beta_affordance: Annotated[float, Field(ge=-1000, le=1000)] = 2.0
    beta_q: Annotated[float, Field(ge=-1000, le=1000)] = 8.0
    # Q-learning's step size (on unit-norm features: the share of the TD error corrected at the
    # image updated) and discount.
    alpha: Annotated[float, Field(gt=0, le=1)] = 0.1
    gamma: Annotated[float, Field(gt=0, le=1)] = 0.9
    # Q's features: the unit-norm abstraction alone (false), or with a bias feature shared by
    # every image (true: an update at one image moves every image's Q by at least half as much).
    q_bias: bool = False
    motor_noise: bool = True
    # The imagined goal test counts the toy's cells in the area square grown by this (m), where
    # its errors against the real reward balance (benchmarks/goal_test.py; docs/model.md, The lab).
    goal_area_margin: Annotated[float, Field(ge=0, le=0.05)] = 0.005
    # Real sequences run side by side (trial and error learns from each batch in order).
    batch_sequences: Annotated[int, Field(ge=1, le=256)] = 2
    planning: PlanningConfig = PlanningConfig()


class StudyConfig(_Section):
    """Ages and how each hypothesis maps them (docs/model.md)."""

    ages: Annotated[
        tuple[Annotated[int, Field(ge=0, le=1200)], ...], Field(min_length=2, max_length=50)
    ] = (14, 16, 18, 20, 22, 24)
    # H1: planning sequences per age (paper: 0 to 50 in steps of 10).
    h1_sequences: tuple[Annotated[int, Field(ge=0, le=10_000)], ...] = (0, 10, 20, 30, 40, 50)
    # H2: skills per age, P and R included (paper: 3 to 7; five levels over six ages, so the
    # last two ages share the full set), with planning (or learning) sequences fixed.
    h2_skills: tuple[Annotated[int, Field(ge=2, le=100)], ...] = (3, 4, 5, 6, 7, 7)
    h2_sequences: Annotated[int, Field(ge=0, le=10_000)] = 50
    infants: Count = 10
    # The designs `compare` runs, as hypothesis:strategy (paper Figs. 8a, 8b, 9, 11a-c).
    designs: tuple[str, ...] = ("h1:planning", "h2:planning", "h2:trial-and-error")
    # Cross-section infants: the longitudinal group at every age ("shared", as the paper's
    # figures allow: ten simulated infants per age, a sixth of the free play), or distinct seeds
    # at every age (independent groups, as in the infant study: sixty infants to learn).
    cross_section_seeds: Literal["distinct", "shared"] = "shared"
    # Suddenness: an individual far curve must rise at least this much to count; bootstrap size.
    min_rise: Annotated[float, Field(gt=0, le=1)] = 0.2
    bootstrap: Annotated[int, Field(ge=100, le=1_000_000)] = 2000

    @field_validator("ages")
    @classmethod
    def _ages_rise(cls, v):
        if any(b <= a for a, b in zip(v, v[1:])):
            raise ValueError("ages must rise, each given once")
        return v

    @field_validator("h1_sequences", "h2_skills")
    @classmethod
    def _one_per_age(cls, v, info):
        ages = info.data.get("ages", ())
        if len(v) != len(ages):
            raise ValueError(f"needs one value per age ({len(ages)}), got {len(v)}")
        return v

    @field_validator("h2_skills")
    @classmethod
    def _skills_never_lost(cls, v):
        # An infant keeps what it had and gains more (docs/model.md, Ages and hypotheses).
        if any(b < a for a, b in zip(v, v[1:])):
            raise ValueError("H2's skill counts may not fall with age")
        return v

    @field_validator("designs")
    @classmethod
    def _designs_once(cls, v):
        if len(set(v)) != len(v):
            raise ValueError("each design once")
        return v


class ClaimsConfig(_Section):
    """The thresholds of the paper's claims and of the lab's targets, held once: `compare` (its
    verdicts and `--check`) and benchmarks/lab.py read them from here."""

    # Close success at every age, both hypotheses (and planning 50 in the lab).
    close_min: Fraction = 0.9
    # Far success at the youngest age (planning 0) at most, at the oldest (planning 50) at least.
    far_young_max: Fraction = 0.2
    far_old_min: Fraction = 0.7
    # Trial and error's far success below planning's by at most this (mean over the ages).
    te_gap_max: Fraction = 0.2
    # Suddenness is judged only when at least this share of each design's infants (and two) has
    # a far curve rising by `study.min_rise`: a CI from one infant is no comparison.
    min_rising_share: Fraction = 0.5
    # The lab: close with affordances alone (planning 0) at least; far at planning 50 at least
    # this above planning 0. (Far with P, R and T alone is reported, no target: a T that
    # leaves the tool behind the toy is a hook, docs/model.md, Costs.)
    close_no_planning_min: Fraction = 0.85
    far_rise_min: Fraction = 0.3
    # The two-step structure per infant (docs/model.md; study/measures.route_targets): from far
    # every single skill retrieves in at most route_single_max of runs, in at least
    # route_single_infants of the infants; some skill then R in at least route_pair_min, in
    # route_pair_infants; R from close in route_close_R_min, in route_close_R_infants; every far
    # condition affords W or S and none R, in route_afford_infants; the lab's far posture affords
    # at least route_side_skills skills, in route_side_infants.
    route_single_max: Fraction = 0.1
    route_single_infants: Fraction = 0.9
    route_pair_min: Fraction = 0.7
    route_pair_infants: Fraction = 0.8
    route_close_R_min: Fraction = 0.9
    route_close_R_infants: Fraction = 0.9
    # ... and from close every other skill close affords then R in route_close_pair_min, in
    # route_close_pair_infants (what affordances alone do at close keeps the toy retrievable).
    route_close_pair_min: Fraction = 0.8
    route_close_pair_infants: Fraction = 0.7
    route_afford_infants: Fraction = 0.7
    route_side_skills: Annotated[int, Field(ge=1, le=7)] = 4
    route_side_infants: Fraction = 0.7


class TrialConfig(_Section):
    duration: Annotated[float, Field(gt=0, le=20)] = 5.0


class Config(_Section):
    physics: PhysicsConfig = PhysicsConfig()
    camera: CameraConfig = CameraConfig()
    scene: SceneConfig = SceneConfig()
    perception: PerceptionConfig = PerceptionConfig()
    trial: TrialConfig = TrialConfig()
    learning: LearningConfig = LearningConfig()
    lab: LabConfig = LabConfig()
    study: StudyConfig = StudyConfig()
    claims: ClaimsConfig = ClaimsConfig()
    conditions: dict[str, ConditionConfig] = Field(default_factory=default_conditions)
    # The states besides `close` that R's hooked primitive practises from ...
    hooked_starts: dict[str, ConditionConfig] = Field(default_factory=default_hooked_starts)
    # ... and those where an event skill leaves the toy from `close`: R is measured from them
    # (benchmarks/retrieve_probe.py, hook_ends.py), not practised.
    moved_starts: dict[str, ConditionConfig] = Field(default_factory=default_moved_starts)
    # Which condition the lab calls `far` (the paper uses the fourth posture).
    lab_far_condition: str = "far_side"

    @field_validator("conditions")
    @classmethod
    def _four_conditions(cls, v: dict[str, ConditionConfig]) -> dict[str, ConditionConfig]:
        if "close" not in v or len(v) < 2:
            raise ValueError("needs `close` and at least one far condition")
        return v

    @field_validator("lab_far_condition")
    @classmethod
    def _a_far_condition(cls, v: str, info) -> str:
        names = sorted(set(info.data.get("conditions", {})) - {"close"})
        if v not in names:
            raise ValueError(f"must name a far condition ({', '.join(names)})")
        return v

    @model_validator(mode="after")
    def _a_trial_fits_its_steps(self):
        """Settings valid one by one that contradict each other."""
        from tooluse_cli.bodies.modelgen import TABLE_CENTRE_XY, TABLE_SIZE, TOY_RADIUS

        half = np.array(TABLE_SIZE[:2]) / 2 - TOY_RADIUS
        shift = np.array(self.scene.toy_shift or (0.0, 0.0))
        for group, states in (
            ("conditions", self.conditions),
            ("hooked_starts", self.hooked_starts),
        ):
            for name, c in states.items():
                if np.any(np.abs(np.add(c.toy_xy, shift) - TABLE_CENTRE_XY) > half):
                    raise ConfigError(
                        f"config: `{group}.{name}.toy_xy` ({c.toy_xy[0]:g}, {c.toy_xy[1]:g})"
                        f"{' with scene.toy_shift' if self.scene.toy_shift else ''} puts the toy "
                        f"off the table (x {TABLE_CENTRE_XY[0] - half[0]:.3f} to "
                        f"{TABLE_CENTRE_XY[0] + half[0]:.3f}, y {TABLE_CENTRE_XY[1] - half[1]:.3f} "
                        f"to {TABLE_CENTRE_XY[1] + half[1]:.3f})"
                    )
        duration = self.trial.duration
        if duration < self.physics.time_step:
            raise ConfigError(
                f"config: `trial.duration` ({duration:g} s) is shorter than one physics "
                f"step (`physics.time_step` {self.physics.time_step:g} s)"
            )
        if self.physics.record_period > duration:
            raise ConfigError(
                f"config: `physics.record_period` ({self.physics.record_period:g} s) is "
                f"longer than the trial (`trial.duration` {duration:g} s)"
            )
        return self


# ------------------------------------------------------------------ loading --


def profiles() -> dict[str, dict[str, Any]]:
    """The named profiles shipped with the package (`profiles.toml`)."""
    text = resources.files("tooluse_cli").joinpath("profiles.toml").read_text()
    return tomllib.loads(text)


def parse_override(item: str) -> tuple[list[str], Any]:
    """`a.b=value` -> (["a", "b"], value); the value is read as TOML, else taken as a string."""
    key, sep, raw = item.partition("=")
    if not sep or not key.strip():
        raise ConfigError(f"--set {item!r}: expected key=value")
    if any(ch in item for ch in "\n\r\x00"):
        raise ConfigError(
            f"--set {key.strip()!r}: the value holds a line break or NUL; give one line"
        )
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    except RecursionError:
        raise ConfigError(f"--set {key.strip()}: the value is nested too deeply to read") from None
    return [k.strip() for k in key.split(".")], value


def _merge(base: dict[str, Any], extra: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for k, v in extra.items():
        out[k] = _merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def _nest(path: list[str], value: Any) -> dict[str, Any]:
    for key in reversed(path):
        value = {key: value}
    return value


def _describe(err: ValidationError) -> str:
    """One line for the first schema violation: the dotted key and what is allowed."""
    e = err.errors()[0]
    loc = ".".join(str(p) for p in e["loc"])
    # An unknown key that was retired, or a removed section of retired keys (`learning.retrieve`)
    retired = loc in RETIRED or any(key.startswith(f"{loc}.") for key in RETIRED)
    if e["type"] == "extra_forbidden" and retired:
        return (
            f"config: `{loc}` was retired with the variants it switched: today's model is "
            f"the one the paper profile ran (CHANGELOG.md, the model is the defaults)"
        )
    if e["type"] == "extra_forbidden":
        section: Any = Config
        for part in e["loc"][:-1]:
            field = section.model_fields.get(str(part)) if isinstance(section, type) else None
            section = field.annotation if field is not None else None
        allowed = (
            sorted(section.model_fields)
            if isinstance(section, type) and issubclass(section, BaseModel)
            else []
        )
        hint = f" (allowed: {', '.join(allowed)})" if allowed else ""
        return f"config: unknown key `{loc}`{hint}"
    msg = e["msg"].removeprefix("Value error, ")
    got = e.get("input")
    if isinstance(got, dict):  # a section's own check names what it found
        return f"config: {msg}"
    return f"config: `{loc}`: {msg} (got {got!r})"


def _read_config_file(path: Path) -> dict[str, Any]:
    text = read_user_text(path, "config file", ConfigError)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"config file {path}: not valid TOML ({exc})") from None
    except RecursionError:
        raise ConfigError(f"config file {path}: nested too deeply to read") from None


def load_config(
    profile: str | None = None,
    config_file: Path | None = None,
    overrides: list[str] | tuple[str, ...] = (),
) -> Config:
    """Resolve defaults < profile < file < overrides into a validated `Config`. Every layer
    refines the defaults (a partial table keeps the other fields of its section)."""
    data: dict[str, Any] = Config().model_dump()
    if profile is not None:
        known = profiles()
        if profile not in known:
            raise ConfigError(f"unknown profile {profile!r} (known: {', '.join(sorted(known))})")
        data = _merge(data, known[profile])
    if config_file is not None:
        data = _merge(data, _read_config_file(config_file))
    for item in overrides:
        path, value = parse_override(item)
        data = _merge(data, _nest(path, value))
    try:
        return Config.model_validate(data)
    except ValidationError as err:
        raise ConfigError(_describe(err)) from None


def config_to_dict(cfg: Config) -> dict[str, Any]:
    """The resolved config as plain JSON-able data (recorded with every result)."""
    return cfg.model_dump(mode="json")
