"""Free play, the intrinsic-motivation phase (the paper's Section II-B), one job a room, in the
order `FreePlay.run` calls them:

1. `exploration`: random DMPs for the whole budget; each trial's camera change goes to the IM
   detectors, and a novel event goes to
2. `focus`: the event focus learns the event's skill (one primitive per initial posture), checks
   it with `competence` and inhibits the event once it is competent or out of refocuses;
   every skill is learned by `learn`, which ties its practice to `search` (PI^BB's loop, from
   the best of the actions that produced the event);
3. `extrinsic`: R and P, from exploration's best random actions and the experimenter's reward;
4. `affordances`: every skill's noisy runs from every condition and from where the event skills
   leave the scene, which `play` fits affordances and forward models to.

Each acts through `practice` (the infant's streams, runs and trial count). Free play is separable
by event class: exploratory actions do not depend on what was learned, each skill is learned at
the detections of its own event with its own streams, R and P start from the best random actions,
and every affordance run has its own noise stream and records which skill led to its start. So an
infant with fewer detectors has exactly a subset of a fuller infant's skills and data
(`SkillLibrary.restricted`), which is how the study grows an infant under hypothesis 2."""

from tooluse_cli.phases.free_play.exploration import Exploration
from tooluse_cli.phases.free_play.play import FreePlay

__all__ = ["Exploration", "FreePlay"]
