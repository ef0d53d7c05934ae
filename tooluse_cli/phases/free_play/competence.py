"""Competence: how reliably a just-learned event skill produces its event, measured on fresh
noisy runs from each condition, and the one number that decides whether it is inhibited
(docs/model.md, Free play)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from tooluse_cli.mind.tasks import toy_at_tip
from tooluse_cli.phases.rollouts import name_code, repeated_jobs

if TYPE_CHECKING:
    from tooluse_cli.phases.free_play.practice import Practice


def competence(
    play: Practice,
    task,
    theta,
    attempt: int,
    conditions: list[str] | None = None,
    tips: dict[str, list] | None = None,
) -> dict[str, float]:
    """A skill's success rate from each condition over `learning.competence.runs` runs with
    motor noise (own streams per attempt). In `learning.competence.rounds` rounds, a condition
    stops once the threshold is settled for it (too many failures to reach it, or enough
    successes): the decision to inhibit is the full check's, a rate below the threshold is then
    measured on fewer runs. `tips`, if given, gets by condition the end states of the runs that
    left the toy at the tool tip (`tasks.toy_at_tip`: where R after the skill practises)."""
    hits = check_hits(play, task, theta, attempt, conditions, tips)
    return {c: float(np.mean(h)) for c, h in hits.items()}


def check_hits(
    play: Practice,
    task,
    theta,
    attempt: int,
    conditions: list[str] | None = None,
    tips: dict[str, list] | None = None,
) -> dict[str, list[bool]]:
    """The competence check's outcomes, run by run, per condition (see `competence`), of every
    condition or those named (a refocus of some of a skill's gated primitives)."""
    L = play.L
    n = L.competence.runs
    key = (play.seed, 0xC0E, name_code(task.name), attempt)
    hits: dict[str, list[bool]] = {
        c: [] for c in (play.states if conditions is None else conditions)
    }
    rounds = L.competence.check_rounds
    for r in range(rounds):
        upto = n * (r + 1) // rounds
        which = {
            c: range(len(h), upto)
            for c, h in hits.items()
            if not check_settled(h, n, L.competence.threshold)
        }
        if not which:
            break
        rollouts = iter(
            play.map(
                repeated_jobs(task.name, theta, play.states, n, key, L, which),
                f"{task.name}/competence",
            )
        )
        for c, runs in which.items():
            for _ in runs:
                r = next(rollouts)
                hits[c].append(bool(task.success(r)))
                if tips is not None and toy_at_tip(play.cfg, r):
                    tips.setdefault(c, []).append(r.end)
    return hits


def competence_score(learning, rates: dict[str, float]) -> float:
    """One number for a skill's check rates (`learning.competence.over`): the best condition's,
    the best far condition's (the far postures afford every event skill, so it must work from
    them, not only from `close`), or the worst far condition's (a gated skill then refocuses
    until each far posture's primitive is competent)."""
    over = learning.competence.over
    far = [v for c, v in rates.items() if over == "best" or c != "close"]
    return min(far) if over == "every_far" else max(far)


def check_settled(hits: list[bool], runs: int, threshold: float) -> bool:
    """Is a condition's outcome against the threshold settled after these of its `runs` check
    runs: too many failures to reach it, or enough successes?"""
    needed = int(np.ceil(threshold * runs - 1e-9))
    return len(hits) - sum(hits) > runs - needed or sum(hits) >= needed
