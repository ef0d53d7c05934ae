"""Q-values linear in the abstraction (the paper's "Q-learning connections")."""

from __future__ import annotations

import numpy as np


def features(image: np.ndarray, bias: bool = False) -> np.ndarray:
    """The unit-norm abstraction (step sizes then mean the same for every image), with a bias
    feature appended if `bias` (off by default, as `lab.q_bias`)."""
    x = np.asarray(image, float).ravel()
    n = np.linalg.norm(x)
    x = x / n if n > 0 else x
    return np.r_[x, 1.0] if bias else x


class LinearQ:
    """Q(s, a) = w_a . phi(s), one weight vector per skill, learned by Q-learning."""

    def __init__(self, skills, dim: int, alpha: float, gamma: float, bias: bool = False):
        self.skills = list(skills)
        self.bias = bias
        self.w = {a: np.zeros(dim + bias) for a in self.skills}
        self.alpha, self.gamma = alpha, gamma

    def features(self, image) -> np.ndarray:
        return features(image, self.bias)

    def value(self, image, skill: str) -> float:
        return float(self.w[skill] @ self.features(image))

    def values(self, image) -> dict[str, float]:
        phi = self.features(image)
        return {a: float(w @ phi) for a, w in self.w.items()}

    def update(
        self,
        image,
        skill: str,
        reward: float,
        next_image,
        next_skills,
        done: bool,
        alpha: float | None = None,
    ) -> float:
        """One Q-learning step, with step size `alpha` (default: the constant one); returns the
        TD error. The target is the reward, plus, unless `done`, gamma times the best Q among
        `next_skills` in the next image."""
        target = reward
        if not done and next_skills:
            target += self.gamma * max(self.value(next_image, b) for b in next_skills)
        phi = self.features(image)
        delta = target - float(self.w[skill] @ phi)
        self.w[skill] += (self.alpha if alpha is None else alpha) * delta * phi
        return delta
