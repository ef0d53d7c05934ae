"""Errors a user can cause, and reading the files a user names. The CLI turns each error into one
line on stderr and exit code 2."""


class UserError(Exception):
    """Bad input: a config, a name, a path. The message is the whole story, no traceback."""


class ConfigError(UserError):
    """A config file, profile or --set override that does not fit the schema."""


def read_user_text(path, what: str, error: type[UserError] = UserError) -> str:
    """A text file the user named (a config, a CSV), read whole as UTF-8; every failure is one
    `error` naming it: missing, not a regular file (a directory, or a FIFO that would block
    the read), unreadable, not UTF-8."""
    from pathlib import Path

    path = Path(path)
    try:
        if path.exists() and not path.is_file():
            raise error(f"{what} {path}: is not a regular file")
        return path.read_bytes().decode("utf-8")
    except OSError as exc:
        raise error(f"{what} {path}: {exc.strerror or exc}") from None
    except UnicodeDecodeError as exc:
        raise error(f"{what} {path}: not UTF-8 text (byte {exc.start})") from None


class SimulationError(UserError):
    """The physics could not go on (a non-finite state): settings or a start state the
    simulation cannot handle. Deterministic, so rerunning the same job meets it again."""
