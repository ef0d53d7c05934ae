"""Skill optimisers: the one box of the paper's architecture that searches a skill's DMP
parameters (docs/model.md, Motor skills). Free play's learning loop (phases/free_play/search.py)
drives any optimiser through the same four things, so that a researcher's CMA-ES or goal
explorer plugs in beside PI^BB (the `tooluse_skill_optimisers` hook, docs/plugins.md) and is
compared with it on the same motor-noise draws.

An optimiser is made by a factory item, `create(theta, sigma, rng, samples, config)`:
theta the start (D,), sigma per-parameter exploration noise (D,), rng its own random stream
(never the motor noise's), samples the parameter vectors per `ask`, config the resolved
`Config`. It then has
    ask() -> (samples, D)   the parameter vectors to evaluate next,
    tell(costs)             their mean costs (samples,), lower is better,
    mean -> (D,)            its current estimate (a final candidate of the loop),
    samples                 how many vectors an ask returns (its budget per update).
The first vector of every ask is to be the optimiser's mean (the incumbent, as dmpbbo's PI^BB
runs it): the loop counts it as the mean's run."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from tooluse_cli.motor.pibb import PIBB, GaussianSearch


@runtime_checkable
class SkillOptimiser(Protocol):
    samples: int

    def ask(self) -> np.ndarray: ...

    def tell(self, costs: np.ndarray) -> None: ...

    @property
    def mean(self) -> np.ndarray: ...


class RandomSearch(GaussianSearch):
    """Plain random search: each ask samples around the cheapest vector told so far (the start
    until one beats it), with Gaussian noise that decays as PI^BB's does. No averaging: a
    baseline that shows what PI^BB's reward-weighted mean adds."""

    def _move(self, costs: np.ndarray, samples: np.ndarray) -> np.ndarray:
        return self.best_theta


class PibbFactory:
    name = "pibb"
    description = "PI^BB: reward-weighted averaging of Gaussian perturbations (Stulp & Sigaud)"

    def create(self, theta, sigma, rng, samples, config):
        s = config.learning
        return PIBB(
            theta,
            sigma,
            rng,
            n_samples=samples,
            h=s.pibb.h,
            decay=s.search.decay,
            first_is_mean=True,
        )


class RandomSearchFactory:
    name = "random"
    description = "random search around the cheapest parameters so far (a baseline)"

    def create(self, theta, sigma, rng, samples, config):
        s = config.learning.search
        return RandomSearch(theta, sigma, rng, samples=samples, decay=s.decay, first_is_mean=True)


BUILT_IN = (PibbFactory(), RandomSearchFactory())
