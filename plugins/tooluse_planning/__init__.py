"""Built-in lab strategy `planning`: Dyna-style planning through the forward models.

Before acting, `sequences` imagined sequences start from the condition's image; each step
chooses a skill by the lab's softmax rule on the imagined image (`lab.planning.beta_q` on Q),
imagines its outcome with the skill's forward model, gets reward 1 when the imagined image
matches the goal (the toy in the area) and updates Q on the imagined transition. The imagined
outcome is one the infant saw, drawn by its kernel weight (`lab.planning.model` = sample: an
imagined chain works as often as it did in free play), so Q converges to the chains that work
for real rather than locking onto one that works only in a blend of outcomes (docs/model.md, The
lab). No simulation: imagination is free of motor noise, which is why it learns faster than
trial and error (paper Section III-B)."""

from __future__ import annotations

from tooluse_cli import hookimpl

__version__ = "0.1.0"


class Planning:
    name = "planning"
    description = "imagined sequences through the forward models, Q-learning on them"

    def learn(self, lab, condition, sequences, q):
        P = lab.cfg.lab.planning
        # Imagination draws (the sample model's outcomes, its choices) from the lab's stream.
        rng = lab.rng if P.model == "sample" else None
        updates = dict.fromkeys(q.skills, 0)
        start = lab.library.condition_images[condition]
        for _ in range(sequences):
            image = start
            for t in range(lab.max_actions):
                skill, _, _ = lab.choose(image, q, beta_q=P.beta_q)
                imagined = lab.imagine(image, skill, rng)
                reward = 1.0 if lab.imagined_goal(imagined) else 0.0
                done = reward > 0 or t == lab.max_actions - 1
                alpha = q.alpha / (1.0 + P.alpha_decay * updates[skill])
                q.update(image, skill, reward, imagined, lab.afforded(imagined), done, alpha)
                updates[skill] += 1
                if reward > 0:
                    break
                image = imagined


@hookimpl
def tooluse_lab_strategies(config):
    return [Planning()]
