"""The routes to the toy an infant's skills open (docs/model.md, the two-step structure): from a
start, how often each single skill retrieves the toy, and each skill h followed by R, under motor
noise.

The far condition needs two steps: no single skill (R included) may retrieve from it, and some
hooking skill h followed by R should. Measuring that directly on a library takes seconds of
simulation where a lab run takes minutes, and tells which skill is the hook."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tooluse_cli.bodies.state import condition_state
from tooluse_cli.config import Config
from tooluse_cli.mind.library import SkillLibrary
from tooluse_cli.mind.tasks import in_area
from tooluse_cli.phases.rollouts import name_code, run_dmp, skill_job


@dataclass(frozen=True)
class Routes:
    """Retrieval rates from one start condition over `runs` noisy executions each."""

    condition: str
    runs: int
    single: dict[str, float]  # skill alone
    then_r: dict[str, float]  # skill h, then R from where h left the tool (h != R)

    def best_pair(self) -> tuple[str | None, float]:
        if not self.then_r:
            return None, 0.0
        h = max(self.then_r, key=lambda k: (self.then_r[k], k))
        return h, self.then_r[h]

    def as_dict(self) -> dict:
        h, rate = self.best_pair()
        return {
            "condition": self.condition,
            "runs": self.runs,
            "single": self.single,
            "then_R": self.then_r,
            "best_single": max(self.single.values(), default=0.0),
            "best_hook": h,
            "best_hook_then_R": rate,
        }


def route_rates(
    cfg: Config,
    library: SkillLibrary,
    executor,
    condition: str,
    runs: int,
    skills: list[str] | None = None,
) -> Routes:
    """Each of `skills` (default: all the infant's) alone from `condition`, and each other of
    them followed by R (when the infant has R: R after it, as the lab runs it); each run with its
    own noise stream, so rates do not depend on the workers. After the first step of a pair the
    toy may already be in the area: that run counts as retrieved (the lab's sequence would end
    there)."""
    start = condition_state(cfg, condition)
    home = start.posture
    skills = sorted(library.skills if skills is None else skills)
    L = cfg.learning

    def jobs(name: str, starts: list, step: int, after: str | None = None) -> list:
        parameters = library.skills[name].parameters
        return [
            skill_job(
                name,
                parameters,
                st,
                home,
                np.random.default_rng(
                    [library.seed, 0x2007E, name_code(condition), name_code(name), step, k]
                ),
                L,
                after=after,
            )
            for k, st in enumerate(starts)
        ]

    first = {n: jobs(n, [start] * runs, 0) for n in skills}
    flat = executor.map(run_dmp, [j for js in first.values() for j in js])
    done = {n: flat[i * runs : (i + 1) * runs] for i, n in enumerate(skills)}
    single = {n: float(np.mean([in_area(cfg, r.end.toy.xyz) for r in done[n]])) for n in skills}
    then_r: dict[str, float] = {}
    if "R" in library.skills:
        hooks = [n for n in skills if n != "R"]
        second = {h: jobs("R", [r.end for r in done[h]], name_code(h), h) for h in hooks}
        flat = executor.map(run_dmp, [j for js in second.values() for j in js])
        for i, h in enumerate(hooks):
            after = flat[i * runs : (i + 1) * runs]
            ok = [
                in_area(cfg, a.end.toy.xyz) or in_area(cfg, b.end.toy.xyz)
                for a, b in zip(done[h], after)
            ]
            then_r[h] = float(np.mean(ok))
    return Routes(condition, runs, single, then_r)
