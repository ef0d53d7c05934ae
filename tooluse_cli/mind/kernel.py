"""A Gaussian-kernel regressor on abstraction images (Nadaraya-Watson).

One piece of code serves both learners of the paper's Fig. 2 that map an image to something:
affordances (image -> probability that a skill achieves its outcome) and forward models
(image -> the image expected after the skill). Far from all training images it answers like
its nearest neighbour (the softmax below is computed stably), never with NaN."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass
class KernelRegressor:
    inputs: np.ndarray  # (n, D) training images, flattened
    targets: np.ndarray  # (n, m)
    bandwidth: float

    def _weights(self, x: np.ndarray) -> np.ndarray:
        """x (D,) or (B, D) -> (B, n): the normalised kernel weight of every training row."""
        xb = np.atleast_2d(np.asarray(x, np.float64))
        d2 = (xb**2).sum(1)[:, None] - 2 * xb @ self.inputs.T + (self.inputs**2).sum(1)[None, :]
        logits = -np.maximum(d2, 0.0) / (2 * self.bandwidth**2)
        w = np.exp(logits - logits.max(1, keepdims=True))
        w /= w.sum(1, keepdims=True)
        return w

    def predict(self, x: np.ndarray) -> np.ndarray:
        """x (D,) or (B, D) -> (m,) or (B, m): the kernel-weighted mean of the targets."""
        out = self._weights(x) @ self.targets
        return out[0] if np.ndim(x) == 1 else out

    def sample(self, x: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """x (D,) -> (m,): one training target, drawn with its kernel weight (a sample model,
        as in Dyna: an outcome that happened, where `predict` gives their blend)."""
        return self.targets[int(rng.choice(len(self.targets), p=self._weights(x)[0]))]

    @classmethod
    def fit(cls, inputs, targets, bandwidth: float) -> "KernelRegressor":
        X = np.asarray(inputs, np.float64).reshape(len(inputs), -1)
        Y = np.asarray(targets, np.float64).reshape(len(targets), -1)
        if len(X) == 0 or len(X) != len(Y):
            raise ValueError(
                f"need matching non-empty inputs and targets, got {len(X)} and {len(Y)}"
            )
        return cls(X, Y, float(bandwidth))
