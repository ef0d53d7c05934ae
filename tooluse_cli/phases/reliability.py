"""How reliably an infant's skills achieve their outcomes: fresh executions with motor noise from
every condition.

A library's own `success` rates come from the executions that trained its affordances
(`learning.affordance.repeats` = 3), too few to tell a skill that works 8
times in 10 from one that works every time; this measures with as many runs as asked, each
with its own noise stream, so the numbers do not depend on the workers or on each other."""

from __future__ import annotations

from tooluse_cli.bodies.state import condition_state
from tooluse_cli.config import Config
from tooluse_cli.mind.library import SkillLibrary
from tooluse_cli.mind.tasks import make_tasks
from tooluse_cli.phases.rollouts import name_code, repeated_jobs, run_dmp, success_by_condition


def success_rates(
    cfg: Config, library: SkillLibrary, detectors: dict, executor, runs: int
) -> dict[str, dict[str, float]]:
    """{skill: {condition: share of `runs` noisy executions that achieved its outcome}}.
    `detectors`: the infant's (they define the event skills' outcomes)."""
    tasks = make_tasks(cfg, detectors)
    states = {c: condition_state(cfg, c) for c in cfg.conditions}
    jobs = {
        name: repeated_jobs(
            name,
            skill.parameters,
            states,
            runs,
            (library.seed, 0x5E1, name_code(name)),
            cfg.learning,
        )
        for name, skill in library.skills.items()
    }
    rollouts = iter(executor.map(run_dmp, [job for js in jobs.values() for job in js]))
    return {
        name: success_by_condition(tasks[name], [next(rollouts) for _ in js], list(states), runs)
        for name, js in jobs.items()
    }
