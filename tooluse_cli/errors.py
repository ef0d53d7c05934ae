"""Errors a user can cause. The CLI turns each into one line on stderr and exit code 2."""


class UserError(Exception):
    """Bad input: a config, a name, a path. The message is the whole story, no traceback."""


class ConfigError(UserError):
    """A config file, profile or --set override that does not fit the schema."""


class SimulationError(UserError):
    """The physics could not go on (a non-finite state): settings or a start state the
    simulation cannot handle. Deterministic, so rerunning the same job meets it again."""
