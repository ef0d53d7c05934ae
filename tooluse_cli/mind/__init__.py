"""The infant's knowledge (numpy only): skill tasks, the skill library, affordances and
forward models."""
