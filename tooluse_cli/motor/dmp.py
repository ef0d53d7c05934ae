"""Discrete DMP for the 7 joints; a whole batch of rollouts is integrated at once."""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from tooluse_cli.bodies import kinematics as kin


@dataclass(frozen=True)
class DMP:
    n_basis: int = 10
    samples: int = 101  # trajectory samples over the duration (incl. both ends)
    substeps: int = 4  # Euler steps per sample
    alpha_z: float = 25.0
    alpha_x: float = 4.6  # x(end) = exp(-4.6) ~ 0.01

    @property
    def beta_z(self) -> float:
        return self.alpha_z / 4.0  # critically damped

    @property
    def n_params(self) -> int:
        return 7 * self.n_basis + 7

    def split(self, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """theta (..., n_params) -> weights (..., 7, n_basis), goal (..., 7)."""
        theta = np.asarray(theta, float)
        w = theta[..., : 7 * self.n_basis].reshape(*theta.shape[:-1], 7, self.n_basis)
        return w, theta[..., 7 * self.n_basis :]

    def join(self, weights: np.ndarray, goal: np.ndarray) -> np.ndarray:
        return np.concatenate([np.reshape(weights, (*np.shape(goal)[:-1], -1)), goal], axis=-1)

    def _basis(self, x: np.ndarray) -> np.ndarray:
        """Normalised Gaussian activations (..., n_basis) at phase x."""
        c = np.exp(-self.alpha_x * np.linspace(0.0, 1.0, self.n_basis))
        h = 1.0 / np.r_[np.diff(c), np.diff(c)[-1]] ** 2
        psi = np.exp(-h * (x[..., None] - c) ** 2)
        return psi / (psi.sum(-1, keepdims=True) + 1e-12)

    def rollout(self, theta: np.ndarray, y0: np.ndarray) -> np.ndarray:
        """Joint trajectories for theta (n_params,) or (K, n_params) from y0 (7,):
        (7, samples) or (K, 7, samples), clipped into Table I (the goal too)."""
        theta = np.asarray(theta, float)
        single = theta.ndim == 1
        w, g = self.split(np.atleast_2d(theta))
        g = kin.clip_to_range(g.T).T
        beta_z = self.beta_z
        y = np.broadcast_to(np.asarray(y0, float), g.shape).copy()
        z = np.zeros_like(y)
        gain, basis = _forcing_gain_and_basis(self)
        n_steps = len(gain)
        ds = 1.0 / n_steps
        # The forcing term of every step at once: it does not depend on the state.
        forcing = gain[:, None, None] * np.einsum("kjb,sb->skj", w, basis)
        out = np.empty((*g.shape, self.samples))
        out[..., 0] = y
        lo, hi = kin.Q_MIN, kin.Q_MAX
        for k in range(n_steps):
            z += ds * (self.alpha_z * (beta_z * (g - y) - z) + forcing[k])
            # np.clip's elementwise max-then-min without its Python wrapper (a quarter of the
            # loop's time); NaN propagates as with np.clip.
            y = np.minimum(np.maximum(y + ds * z, lo), hi)
            if (k + 1) % self.substeps == 0:
                out[..., (k + 1) // self.substeps] = y
        return out[0] if single else out


@lru_cache(maxsize=8)
def _forcing_gain_and_basis(dmp: DMP) -> tuple[np.ndarray, np.ndarray]:
    """Per Euler step, the forcing term's gain alpha_z * beta_z * x (x the canonical phase) and
    the basis activations. They depend only on the DMP's shape, so they are computed once;
    step by step as the integration used them, which keeps rollouts bit-identical to computing
    them inside the loop."""
    n_steps = (dmp.samples - 1) * dmp.substeps
    ds = 1.0 / n_steps
    phase = [np.exp(-dmp.alpha_x * k * ds) for k in range(n_steps)]
    gain = np.array([dmp.alpha_z * dmp.beta_z * x for x in phase])
    basis = np.stack([dmp._basis(np.array(x)) for x in phase])
    gain.flags.writeable = basis.flags.writeable = False
    return gain, basis
