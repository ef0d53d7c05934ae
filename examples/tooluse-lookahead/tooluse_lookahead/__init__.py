"""An example third-party lab strategy, packaged on its own: `lookahead`.

It imagines, once, the outcome of every skill the condition affords and sets Q to 1 for the
skills whose imagined outcome is the goal; everything else is left to the affordances. A
planner with a horizon of one step and no learning: it solves `close` (R) but not `far`, which
needs two steps. Install with `pip install -e examples/tooluse-lookahead`, then
`tooluse plugins` lists it and `tooluse test-lab --strategy lookahead` runs it."""

from tooluse_cli import hookimpl

__version__ = "0.1.0"


class Lookahead:
    name = "lookahead"
    description = "one-step lookahead through the forward models (example plugin)"

    def learn(self, lab, condition, sequences, q):
        image = lab.library.condition_images[condition]
        for skill in lab.afforded(image):
            if lab.imagined_goal(lab.imagine(image, skill)):
                for _ in range(20):
                    q.update(image, skill, 1.0, image, [], done=True)


@hookimpl
def tooluse_lab_strategies(config):
    return [Lookahead()]
