"""What a DMP's parameters do at the blade, from the kinematics alone (no simulator): how far a
perturbation of theta moves the blade along the movement, and a DMP fitted to a joint path (a
demonstration). A search's sigma is set by the first (docs/model.md, Motor skills): PI^BB's
authors ask for exploration above the robot's own noise and inside what the task tolerates, and
here both are centimetres at the blade, not radians."""

from __future__ import annotations

import numpy as np

from tooluse_cli.bodies import kinematics as kin
from tooluse_cli.bodies.tool import BLADE_CENTRE
from tooluse_cli.motor.dmp import DMP

# Every fifth sample of the desired path: the blade's path is smooth at that spacing.
PATH_STRIDE = 5


def blade_path(dmp: DMP, thetas: np.ndarray, y0: np.ndarray) -> np.ndarray:
    """The blade centre's desired path (K, T, 3) for thetas (K, n_params) from posture y0."""
    paths = dmp.rollout(np.atleast_2d(thetas), y0)[..., ::PATH_STRIDE]  # (K, 7, T)
    centre = np.r_[BLADE_CENTRE, 1.0]
    return np.array([[(kin.rake_in_world(q) @ centre)[:3] for q in path.T] for path in paths])


def blade_rms(dmp: DMP, theta: np.ndarray, y0: np.ndarray, perturbations: np.ndarray) -> float:
    """How far perturbations (K, n_params) of theta move the blade: the rms over them and over
    the path of the distance between the perturbed and the unperturbed blade (m)."""
    base = blade_path(dmp, theta, y0)
    moved = blade_path(dmp, theta + perturbations, y0)
    return float(np.sqrt(np.mean(np.sum((moved - base) ** 2, axis=-1))))


def scale_at_blade(
    dmp: DMP,
    theta: np.ndarray,
    y0: np.ndarray,
    sigma: np.ndarray,
    target: float,
    rng: np.random.Generator,
    basis: np.ndarray | None = None,
    draws: int = 32,
) -> tuple[float, float]:
    """The factor on sigma (per parameter, or per direction of `basis`) that makes a sample
    move the blade `target` m rms from theta's path; -> (the factor, the rms it gives). Two
    rounds: the rms is nearly linear in the factor, the second corrects what joint limits bend."""
    unit = rng.standard_normal((draws, len(sigma)))
    to_theta = (lambda e: e) if basis is None else (lambda e: e @ basis.T)  # noqa: E731
    scale = 1.0
    for _ in range(2):
        rms = blade_rms(dmp, theta, y0, to_theta(unit * sigma * scale))
        if rms <= 0:
            break
        scale *= target / rms
    return scale, blade_rms(dmp, theta, y0, to_theta(unit * sigma * scale))


def fit_to_path(dmp: DMP, y0: np.ndarray, path: np.ndarray, rounds: int = 3) -> np.ndarray:
    """The DMP parameters (weights and goal) whose desired path from y0 follows `path` (7, S).
    For a goal, a rollout is linear in the weights (joint limits aside) and its joints decouple,
    so each joint's weights solve one linear least-squares problem on the responses to a unit
    weight. The goal starts at the path's end and is moved by what the fitted rollout misses
    of it, `rounds` times (a DMP's end lags its goal)."""
    n, end = dmp.n_basis, np.asarray(path[:, -1], float)
    goal = end.copy()
    for _ in range(rounds):
        base = dmp.rollout(dmp.join(np.zeros((7, n)), goal), y0)  # (7, S)
        units = np.array([dmp.join(np.tile(np.eye(n)[b], (7, 1)), goal) for b in range(n)])
        response = dmp.rollout(units, y0) - base  # (n, 7, S)
        weights = np.array(
            [np.linalg.lstsq(response[:, j].T, path[j] - base[j], rcond=None)[0] for j in range(7)]
        )
        theta = dmp.join(weights, goal)
        goal = kin.clip_to_range(goal + end - dmp.rollout(theta, y0)[:, -1])
    return theta


def demonstration(
    dmp: DMP, y0: np.ndarray, via: np.ndarray, theta: np.ndarray, lead: float = 0.3
) -> np.ndarray:
    """A skill's primitive shown from another posture: the joint path that moves from y0 to the
    posture `via` in the first `lead` of the movement (a smooth cosine blend), then runs
    `theta`'s own path from `via` in the rest, fitted as one DMP from y0 (`fit_to_path`)."""
    samples = dmp.samples
    first = max(2, int(round(lead * (samples - 1))))
    s = 0.5 - 0.5 * np.cos(np.linspace(0.0, np.pi, first))
    to_via = y0[:, None] + (via - y0)[:, None] * s
    own = dmp.rollout(theta, via)  # (7, samples): the primitive from its own posture
    t_own = np.linspace(0.0, 1.0, samples)
    t_new = np.linspace(0.0, 1.0, samples - first + 1)
    rest = np.array([np.interp(t_new, t_own, own[j]) for j in range(7)])
    return fit_to_path(dmp, y0, np.concatenate([to_via, rest[:, 1:]], axis=1))
