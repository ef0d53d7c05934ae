"""Built-in hypotheses of the paper (Section II-B), registered like any third-party plugin.

h1: infants of every age have all skills; planning capacity grows with age
    (`study.h1_sequences`: 0, 10, ..., 50 sequences at 14, 16, ..., 24 months).
h2: planning is fully developed (`study.h2_sequences` = 50, or as many trial-and-error
    sequences); the IM system grows: `study.h2_skills` skills (P and R always, then the
    events in an order drawn once per infant, so an older infant keeps what it had).
"""

from __future__ import annotations

import numpy as np

from tooluse_cli import hookimpl
from tooluse_cli.study.hypotheses import AgeSettings

__version__ = "0.1.0"


def _age_index(study, age: int) -> int:
    if age not in study.ages:
        raise ValueError(f"age {age} is not one of the study's ages {list(study.ages)}")
    return study.ages.index(age)


class PlanningHypothesis:
    name = "h1"
    description = "all skills at every age; planning sequences grow with age"

    def __init__(self, config):
        self.study = config.study

    def at_age(self, age, infant_seed, events):
        return AgeSettings(tuple(events), self.study.h1_sequences[_age_index(self.study, age)])


class IMEventHypothesis:
    name = "h2"
    description = "planning fixed; the number of IM events (skills) grows with age"

    def __init__(self, config):
        self.study = config.study

    def order(self, infant_seed, events) -> tuple[str, ...]:
        """This infant's order of discovering event interests (fixed for life)."""
        rng = np.random.default_rng([infant_seed, 0x4832])
        return tuple(np.asarray(events)[rng.permutation(len(events))].tolist())

    def at_age(self, age, infant_seed, events):
        n_events = max(0, self.study.h2_skills[_age_index(self.study, age)] - 2)  # P, R always
        return AgeSettings(self.order(infant_seed, events)[:n_events], self.study.h2_sequences)


@hookimpl
def tooluse_hypotheses(config):
    return [PlanningHypothesis(config), IMEventHypothesis(config)]
