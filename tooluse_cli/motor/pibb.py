"""PI^BB (Stulp & Sigaud 2012): black-box policy improvement with reward-weighted averaging.

Generic: it knows parameter vectors and costs, nothing about what a rollout does (the *task*
turns outcomes into costs; the caller performs the rollouts)."""

from __future__ import annotations

import numpy as np


class GaussianSearch:
    """What a Gaussian-perturbation optimiser shares (motor/optimisers.py): K samples
    theta_k = theta + eps_k around its centre, eps_k ~ N(0, diag(sigma^2)), the cheapest told so
    far (`best_theta`, `best_cost`), sigma decayed by `decay` per update; a subclass says where
    the centre goes (`_move`). With `first_is_mean` the first sample is the centre itself (eps
    = 0, as dmpbbo's PI^BB runs it): the mean is run and weighed beside its perturbations every
    update, so the centre cannot leave a good incumbent for samples that are all worse."""

    def __init__(
        self,
        theta: np.ndarray,
        sigma: np.ndarray | float,
        rng,
        *,
        samples: int,
        decay: float,
        first_is_mean: bool = False,
    ):
        self.theta = np.asarray(theta, float).copy()
        self.sigma = np.broadcast_to(np.asarray(sigma, float), self.theta.shape).copy()
        self.rng, self.samples, self.decay = rng, samples, decay
        self.first_is_mean = first_is_mean
        self.best_theta, self.best_cost = self.theta.copy(), np.inf
        self._samples: np.ndarray | None = None

    @property
    def mean(self) -> np.ndarray:
        """The current estimate (the centre)."""
        return self.theta

    def ask(self) -> np.ndarray:
        """The K parameter vectors to evaluate next, (K, D)."""
        eps = self.rng.standard_normal((self.samples, self.theta.size)) * self.sigma
        if self.first_is_mean:
            eps[0] = 0.0
        self._samples = self.theta + eps
        return self._samples

    def tell(self, costs: np.ndarray) -> None:
        """Update from the costs (K,) of the last `ask()`."""
        if self._samples is None:
            raise RuntimeError("tell() without ask()")
        costs = np.asarray(costs, float)
        k = int(np.argmin(costs))
        if costs[k] < self.best_cost:
            self.best_cost, self.best_theta = float(costs[k]), self._samples[k].copy()
        self.theta = self._move(costs, self._samples)
        self.sigma *= self.decay
        self._samples = None

    def _move(self, costs: np.ndarray, samples: np.ndarray) -> np.ndarray:
        raise NotImplementedError


class PIBB(GaussianSearch):
    """Weight the samples by P_k ~ exp(-h (J_k - min J) / (max J - min J)); theta <- sum_k P_k
    theta_k; sigma decays."""

    def __init__(
        self,
        theta: np.ndarray,
        sigma: np.ndarray | float,
        rng: np.random.Generator,
        *,
        n_samples: int = 8,
        h: float = 10.0,
        decay: float = 0.9,
        first_is_mean: bool = False,
    ):
        super().__init__(
            theta, sigma, rng, samples=n_samples, decay=decay, first_is_mean=first_is_mean
        )
        self.h = h

    def weights(self, costs: np.ndarray) -> np.ndarray:
        """The samples' weights (K,), summing to 1."""
        costs = np.asarray(costs, float)
        span = costs.max() - costs.min()
        p = np.exp(-self.h * (costs - costs.min()) / span) if span > 0 else np.ones_like(costs)
        return p / p.sum()

    def _move(self, costs: np.ndarray, samples: np.ndarray) -> np.ndarray:
        return self.weights(costs) @ samples
