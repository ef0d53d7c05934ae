"""An example third-party skill optimiser, packaged on its own: `cmaes`, CMA-ES (Hansen) from
the `cmaes` package in place of PI^BB (docs/plugins.md, Write your own optimiser).

Install with `pip install -e examples/tooluse-cmaes`; `tooluse plugins` lists it, and
`--set learning.search.optimiser=cmaes` learns every skill with it.

The optimiser contract (tooluse_cli/motor/optimisers.py) and how CMA-ES meets it:
- `ask()` returns `samples` vectors, the first of them the current mean (the incumbent the
  loop counts as the mean's run); the other `samples - 1` are CMA-ES's population, so CMA-ES
  needs `learning.search.samples` >= 5 (below a population of 4 its rank-mu rate is zero).
- `tell(costs)` gives CMA-ES its population's costs (the mean's run is the loop's, not
  CMA-ES's: it keeps its own update rule).
- `sigma` (per parameter) becomes CMA-ES's step size and its initial covariance: step size
  sigma0 = the largest sigma, covariance diag((sigma / sigma0)^2), so a first sample is
  distributed as PI^BB's, N(theta, diag(sigma^2)).
- Its generator is seeded from the stream it is given (one draw), so the same infant and
  config give the same skill, and the motor noise (another stream) is PI^BB's."""

from __future__ import annotations

import numpy as np
from cmaes import CMA

from tooluse_cli import hookimpl

__version__ = "0.1.0"


class CmaEs:
    """CMA-ES behind the optimiser contract (ask/tell, `mean`, `samples`)."""

    def __init__(self, theta, sigma, rng: np.random.Generator, samples: int):
        if samples < 5:  # below a population of 4 the library's rank-mu rate is 0 (it warns)
            raise ValueError(
                f"cmaes needs learning.search.samples >= 5 (the mean and a population of four "
                f"or more), got {samples}"
            )
        theta = np.asarray(theta, float)
        sigma = np.broadcast_to(np.asarray(sigma, float), theta.shape)
        sigma0 = float(sigma.max())
        self.samples = samples
        self._cma = CMA(
            mean=theta.copy(),
            sigma=sigma0,
            cov=np.diag((sigma / sigma0) ** 2),
            population_size=samples - 1,
            seed=int(rng.integers(2**31 - 1)),
        )
        self._asked: np.ndarray | None = None

    @property
    def mean(self) -> np.ndarray:
        return np.asarray(self._cma.mean, float).copy()

    def ask(self) -> np.ndarray:
        population = [self._cma.ask() for _ in range(self.samples - 1)]
        self._asked = np.array([self.mean, *population])
        return self._asked.copy()

    def tell(self, costs) -> None:
        if self._asked is None:
            raise RuntimeError("tell() without ask()")
        costs = np.asarray(costs, float)
        self._cma.tell([(x, float(c)) for x, c in zip(self._asked[1:], costs[1:])])
        self._asked = None


class CmaEsFactory:
    name = "cmaes"
    description = "CMA-ES (the cmaes package): covariance-adapting evolution strategy (example)"

    def create(self, theta, sigma, rng, samples, config):
        return CmaEs(theta, sigma, rng, samples)


@hookimpl
def tooluse_skill_optimisers(config):
    return [CmaEsFactory()]
