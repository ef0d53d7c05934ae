"""Built-in lab strategy `trial-and-error`: Q-learning on real sequences in the simulator.

No forward models: `sequences` learning sequences are performed for real (the same protocol
as the test), and Q learns from the real rewards."""

from __future__ import annotations

from tooluse_cli import hookimpl

__version__ = "0.1.0"


class TrialAndError:
    name = "trial-and-error"
    description = "real learning sequences in the simulator, Q-learning on real rewards"

    def learn(self, lab, condition, sequences, q):
        if sequences:
            lab.run_sequences(condition, q, sequences, learn=True)


@hookimpl
def tooluse_lab_strategies(config):
    return [TrialAndError()]
