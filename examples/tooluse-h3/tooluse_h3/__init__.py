"""An example third-party hypothesis, packaged on its own: `h3`, planning and IM events both
growing with age (docs/plugins.md, Write your own hypothesis).

At each age the infant has H2's events at that age (`study.h2_skills`: P and R, then the
events in the order H2 draws once per infant) and H1's planning at that age
(`study.h1_sequences`), so an older infant keeps every event and every planning sequence it
had. It is made of the two built-in hypotheses, so it reads the study's own settings as they
do and a change to either carries over. Install with `pip install -e examples/tooluse-h3`;
then `tooluse compare --set 'study.designs=["h1:planning", "h2:planning",
"h2:trial-and-error", "h3:planning"]'` runs it beside them."""

from __future__ import annotations

from tooluse_cli import hookimpl
from tooluse_cli.study.hypotheses import AgeSettings
from tooluse_hypotheses import IMEventHypothesis, PlanningHypothesis

__version__ = "0.1.0"


class BothGrow:
    name = "h3"
    description = "planning sequences and IM events both grow with age (example plugin)"

    def __init__(self, config):
        self.planning, self.events = PlanningHypothesis(config), IMEventHypothesis(config)

    def at_age(self, age, infant_seed, events):
        detectors = self.events.at_age(age, infant_seed, events).detectors
        return AgeSettings(detectors, self.planning.at_age(age, infant_seed, events).sequences)


@hookimpl
def tooluse_hypotheses(config):
    return [BothGrow(config)]
