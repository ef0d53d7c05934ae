"""A low-dimensional search space inside a DMP's parameters (docs/model.md, Motor skills).

A focus has a budget of about fifty evaluated parameter vectors; the DMP has 7 x n_basis
weights and 7 goals. Searching every weight on its own spends less than one evaluation a
parameter, and independent weight noise mostly averages out along the trajectory. The
subspace searches, per joint, a few smooth shapes of its weights (Chebyshev polynomials over
the basis index: an offset, a tilt, a bend, ...) and the goal, around the start, which it keeps
exactly as its origin: theta = theta0 + B z."""

from __future__ import annotations

import numpy as np

JOINTS = 7


def shape_basis(n_basis: int, directions: int) -> np.ndarray:
    """B (7 n_basis + 7, 7 directions + 7): per joint `directions` Chebyshev shapes over its
    weights (max |value| 1, so a unit step moves a weight by at most 1 rad-like unit), and one
    direction per goal joint."""
    if not 1 <= directions <= n_basis:
        raise ValueError(f"directions must be 1..n_basis ({n_basis}), got {directions}")
    shapes = np.polynomial.chebyshev.chebvander(np.linspace(-1.0, 1.0, n_basis), directions - 1)
    B = np.zeros((JOINTS * n_basis + JOINTS, JOINTS * directions + JOINTS))
    for j in range(JOINTS):
        B[j * n_basis : (j + 1) * n_basis, j * directions : (j + 1) * directions] = shapes
    B[JOINTS * n_basis :, JOINTS * directions :] = np.eye(JOINTS)
    return B


def subspace_sigma(B: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    """Each direction's exploration noise: the mean of the per-parameter sigmas it moves,
    weighted by how much it moves them (the weights' sigma for a shape, the goal's for a goal)."""
    weight = np.abs(B)
    return (weight.T @ np.asarray(sigma, float)) / weight.sum(0)
