"""What an age means under a hypothesis: the settings one infant has at one age."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class AgeSettings:
    detectors: tuple[str, ...]  # IM-event detectors the infant has (its skills besides R, P)
    sequences: int  # planning or learning sequences in the lab
