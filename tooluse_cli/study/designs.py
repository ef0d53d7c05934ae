"""What a study runs: designs (hypothesis x lab strategy), which infants (seeds) it follows at
which ages, and the lab jobs that gives, deduplicated.

A lab job is fully described by its setting (infant seed, skills, strategy, sequences,
condition); two designs that ask for the same setting (H1 at 24 months and H2 with all skills,
both planning with 50 sequences) share one job and one result."""

from __future__ import annotations

from dataclasses import dataclass

from tooluse_cli.config import Config
from tooluse_cli.errors import UserError
from tooluse_cli.plugins import pick

CONDITIONS = ("close", "far")


@dataclass(frozen=True)
class Design:
    hypothesis: str
    strategy: str

    @property
    def name(self) -> str:
        return f"{self.hypothesis}-{self.strategy}"


@dataclass(frozen=True)
class LabJob:
    seed: int
    skills: tuple[str, ...]  # sorted
    strategy: str
    sequences: int
    condition: str  # "close" or "far"

    def key(self) -> str:
        from tooluse_cli.phases.lab import setting_key

        return setting_key(self.strategy, self.sequences, self.skills, self.condition)


def parse_designs(items, hypotheses: dict, strategies: dict) -> list[Design]:
    """ "hypothesis:strategy" strings -> designs; unknown names are an error naming the "
    "installed."""
    out = []
    for item in items:
        hyp, sep, strat = item.partition(":")
        if not sep:
            raise UserError(f"design {item!r} is not hypothesis:strategy")
        pick(hypotheses, hyp, "hypothesis")
        pick(strategies, strat, "lab strategy")
        out.append(Design(hyp, strat))
    return out


def longitudinal_seeds(cfg: Config, first_seed: int) -> list[int]:
    """The same infants at every age."""
    return [first_seed + i for i in range(cfg.study.infants)]


def cross_section_seeds(cfg: Config, first_seed: int) -> dict[int, list[int]]:
    """Ten (study.infants) infants per age: distinct seeds per age, or the longitudinal group
    at every age (`study.cross_section_seeds = "shared"`, cheaper)."""
    n = cfg.study.infants
    if cfg.study.cross_section_seeds == "shared":
        return {age: longitudinal_seeds(cfg, first_seed) for age in cfg.study.ages}
    return {age: [first_seed + j * n + i for i in range(n)] for j, age in enumerate(cfg.study.ages)}


@dataclass(frozen=True)
class Cell:
    """One (design, infant, age, condition) point of a curve and the job that measures it."""

    design: str
    seed: int
    age: int
    condition: str
    job: LabJob


def cells(
    cfg: Config,
    designs: list[Design],
    hypotheses: dict,
    events: list[str],
    seeds_by_age: dict[int, list[int]],
) -> list[Cell]:
    """Every point the designs need for these infants. An infant's skills at an age are its
    hypothesis's detectors (those it learned) plus R and P; that filtering happens when the
    job runs, on the infant's library, so a job names the detectors, not learned skills."""
    out = []
    for d in designs:
        hyp = hypotheses[d.hypothesis]
        for age, seeds in seeds_by_age.items():
            for seed in seeds:
                s = hyp.at_age(age=age, infant_seed=seed, events=list(events))
                skills = tuple(sorted(set(s.detectors) | {"P", "R"}))
                for c in CONDITIONS:
                    out.append(
                        Cell(d.name, seed, age, c, LabJob(seed, skills, d.strategy, s.sequences, c))
                    )
    return out
