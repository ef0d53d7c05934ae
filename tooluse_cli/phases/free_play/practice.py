"""Free play's practice runs: one infant's streams, its actions run on the executor, the motor
noise they are practised with, and where its trials go.

Every other room of free play acts through a `Practice`: it draws each purpose's random stream
from the infant's seed (`stream`), so one skill's draws never depend on another's, and it counts
every trial by the part of free play that spent it (`spent`)."""

from __future__ import annotations

import math

import numpy as np

from tooluse_cli import events
from tooluse_cli.bodies.state import condition_state
from tooluse_cli.config import Config
from tooluse_cli.mind.tasks import EXTRINSIC, make_tasks
from tooluse_cli.phases.rollouts import run_dmp, with_motor_noise


class Practice:
    """One infant's practice: its config, tasks, states and executor, and the trials spent."""

    def __init__(
        self,
        cfg: Config,
        seed: int,
        detectors: dict,
        executor,
        progress: events.Progress | None = None,
    ):
        self.cfg, self.L, self.seed = cfg, cfg.learning, seed
        self.detectors = dict(sorted(detectors.items()))
        self.tasks = make_tasks(cfg, self.detectors)
        self.ex = executor
        self.progress = progress or events.ignore
        self.states = {c: condition_state(cfg, c) for c in cfg.conditions}
        # Where skills may practise: the conditions, and R's hooked and moved starts.
        self.practice_states = {
            **self.states,
            **{h: condition_state(cfg, h) for h in [*cfg.hooked_starts, *cfg.moved_starts]},
        }
        # Practice places that are sets of states (R after a skill: that skill's ends): a run
        # "from" one is from one of its states, drawn as `evaluate` says (`add_pool`).
        self.pools: dict[str, list[str]] = {}
        self.diverged = 0
        # Each search's learning curve, by skill: the share of its practice runs that
        # succeeded before the updates (`start_share`) and at each update, with the samples'
        # mean costs (what benchmarks/skill_probe.py plots).
        self.searches: dict[str, list[dict]] = {}
        # Where the trials go, by part of free play ("explore", "affordances", and for each
        # skill "<skill>/<part>": "search" (its starts and updates), "final" (the candidates'
        # repeats), "competence" (its checks)): what a budget cut is weighed against.
        self.spent: dict[str, int] = {}

    @property
    def trials(self) -> int:
        return sum(self.spent.values())

    def stream(self, *key: int) -> np.random.Generator:
        """An independent random stream for one purpose of this infant."""
        return np.random.default_rng([self.seed, *key])

    def map(self, jobs: list, part: str) -> list:
        """Run run_dmp jobs on the executor, counting the trials (by `part` of free play, and
        the void ones)."""
        self.spent[part] = self.spent.get(part, 0) + len(jobs)
        rollouts = self.ex.map(run_dmp, jobs)
        self.diverged += sum(r.diverged for r in rollouts)
        return rollouts

    def practise(self, thetas_and_states, part: str, return_arm=False) -> list:
        """Run (theta, start) pairs; with return_arm (P, R) the arm goes back to the start of
        the chain, which here is always a condition's posture."""
        return self.map(
            [(th, st, st.posture if return_arm else None) for th, st in thetas_and_states], part
        )

    def add_pool(self, name: str, states: list) -> None:
        """A practice place `name` made of `states` (WorldState), each a practice start of its
        own ("<name> #<i>", keyed by the place's name, not by an enumerated place)."""
        self.pools[name] = [f"{name} #{i}" for i in range(len(states))]
        self.practice_states.update(zip(self.pools[name], states))

    def posture_of(self, place: str) -> np.ndarray:
        """Where a practice place starts the arm (a pool: at its first state)."""
        return self.practice_states[self.pools.get(place, [place])[0]].posture

    def drawn(self, conditions: list[str], rng: np.random.Generator) -> list[str]:
        """`conditions` with each pool's entries replaced by its states, a permutation of them
        from `rng` (distinct while there are enough), the same for every theta of one
        evaluation: the samples of an update meet the same starts."""
        out = list(conditions)
        for name, members in self.pools.items():
            at = [i for i, c in enumerate(out) if c == name]
            if at:  # as many permutations as the entries need, drawn in turn
                rounds = math.ceil(len(at) / len(members))
                order = np.concatenate([rng.permutation(len(members)) for _ in range(rounds)])
                for i, k in zip(at, order):
                    out[i] = members[k]
        return out

    def random_action(self, rng: np.random.Generator) -> tuple[np.ndarray, str]:
        """A random DMP from a random condition: its goal about that condition's posture."""
        names = list(self.states)
        c = names[rng.integers(len(names))]
        goal = self.states[c].posture + rng.normal(0.0, self.L.explore.goal_sigma, 7)
        w = rng.normal(0.0, self.L.explore.weight_sigma, 7 * self.L.dmp.n_basis)
        return np.r_[w, goal], c

    def evaluate(
        self,
        task,
        thetas: np.ndarray,
        conditions: list[str],
        rng: np.random.Generator,
        part: str = "search",
        shares: list[float] | None = None,
        expand: bool = True,
        hits: list[np.ndarray] | None = None,
    ) -> np.ndarray:
        """Mean cost of each theta over the conditions, a list that may name one several times
        (practised with motor noise, drawn from `rng`; with `learning.search.common_noise` every
        theta meets the same draw in each practice run). `shares`, if given, gets the share of
        the runs that succeeded (a learning curve's point), `hits` that share per theta. A
        single condition is run `learning.practice.single_condition_repeats` times, unless
        `expand` is false (an event primitive, whose focus spends the runs of one condition of
        the ungated focus). A pool's entries run from its states, drawn first from `rng`
        (`drawn`)."""
        if len(conditions) == 1 and expand:
            conditions = conditions * self.L.practice.single_condition_repeats
        if self.pools:
            conditions = self.drawn(conditions, rng)
        thetas = np.asarray(thetas, float)
        n, runs, dims = len(thetas), len(conditions), thetas.shape[1]
        if not self.L.practice.noise:
            noise = np.zeros((1, runs, dims))
        elif self.L.search.common_noise:
            noise = self.practice_noise(rng, (runs, dims))[None]
        else:
            noise = self.practice_noise(rng, (n * runs, dims)).reshape(n, runs, dims)
        noisy = thetas[:, None] + noise
        rs = self.practise(
            [
                (noisy[i, j], self.practice_states[c])
                for i in range(n)
                for j, c in enumerate(conditions)
            ],
            f"{task.name}/{part}",
            return_arm=task.name in EXTRINSIC,
        )
        if shares is not None or hits is not None:
            success = np.array([bool(task.success(r)) for r in rs], float).reshape(n, runs)
            if shares is not None:
                shares.append(float(success.mean()))
            if hits is not None:
                hits.append(success.mean(1))
        return np.array([task.cost(r) for r in rs]).reshape(n, runs).mean(1)

    def practice_noise(self, rng: np.random.Generator, shape: tuple[int, int]) -> np.ndarray:
        """Motor noise for `shape` = (practice runs, parameters): one draw per run."""
        return with_motor_noise(np.zeros(shape), rng, self.L)

    def optimiser(self):
        """The factory of the skill optimiser `learning.search.optimiser` names."""
        from tooluse_cli.plugins import pick, skill_optimisers

        return pick(skill_optimisers(self.cfg), self.L.search.optimiser, "skill optimiser")
