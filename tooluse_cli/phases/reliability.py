"""How reliably an infant's skills achieve their outcomes: fresh executions with motor noise from
every condition.

A library's own `success` rates come from the executions that trained its affordances
(`learning.affordance_repeats`, 3 in the paper profile), too few to tell a skill that works 8
times in 10 from one that works every time; this measures with as many runs as asked, each
with its own noise stream, so the numbers do not depend on the workers or on each other."""
from __future__ import annotations

import numpy as np

from tooluse_cli.config import Config
from tooluse_cli.mind.library import SkillLibrary
from tooluse_cli.mind.tasks import make_tasks
from tooluse_cli.phases.rollouts import name_code, run_dmp, skill_job
from tooluse_cli.sim.world import condition_state


def success_rates(cfg: Config, library: SkillLibrary, detectors: dict, executor, runs: int
                  ) -> dict[str, dict[str, float]]:
    """{skill: {condition: share of `runs` noisy executions that achieved its outcome}}.
    `detectors`: the infant's (they define the event skills' outcomes)."""
    tasks = make_tasks(cfg, detectors)
    states = {c: condition_state(cfg, c) for c in cfg.conditions}
    items = [(name, c, k) for name in library.skills for c in states for k in range(runs)]
    jobs = [skill_job(name, library.skills[name].theta, states[c], states[c].posture,
                      np.random.default_rng([library.seed, 0x5E1, name_code(name), list(states).index(c), k]),
                      cfg.learning)
            for name, c, k in items]
    hits: dict[str, dict[str, int]] = {name: dict.fromkeys(states, 0) for name in library.skills}
    for (name, c, _), r in zip(items, executor.map(run_dmp, jobs)):
        hits[name][c] += bool(tasks[name].success(r))
    return {name: {c: n / runs for c, n in by_c.items()} for name, by_c in hits.items()}
