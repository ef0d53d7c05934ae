"""What the commands share besides their options: the console, output directories, the run
config, worker pools, and reading names and libraries from the command line."""

from __future__ import annotations

import contextlib
import json
from pathlib import Path
from typing import Optional

from rich.console import Console

from tooluse_cli.config import load_config
from tooluse_cli.errors import UserError

console = Console()


def output_dir(path: Path) -> Path:
    try:
        path.mkdir(parents=True, exist_ok=True)
        probe = path / ".tooluse-write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise UserError(f"output directory {path} is not writable: {exc.strerror or exc}") from None
    return path


def executor_factory(cfg, workers, meshcat: bool = False):
    if meshcat:

        def watching():
            from tooluse_cli.replay import Watching

            live = Watching(cfg)
            Console(stderr=True).print(f"watching live at {live.url}", soft_wrap=True)
            return live

        return watching
    from tooluse_cli.executors import LocalExecutor

    return lambda: LocalExecutor(cfg, workers)


class OnePool:
    """A command's worker pool, started when first asked for and shared after: free play, then
    the lab or the reliability runs, on the same workers (one start-up instead of two: each
    worker imports Drake, builds its World and renders once)."""

    def __init__(self, cfg, workers):
        self._make, self._pool = executor_factory(cfg, workers), None

    def __call__(self):
        if self._pool is None:
            self._pool = self._make()
        return contextlib.nullcontext(self._pool)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return self._pool.__exit__(*exc) if self._pool is not None else False


def run_config(profile, config, set_):
    """The config of a command that runs trials: also checked for conditions whose robot starts
    inside the toy or the table (`scene` renders them anyway, to look at)."""
    from tooluse_cli.plugins import check_plugin_names
    from tooluse_cli.sim.world import check_conditions

    cfg = load_config(profile, config, set_ or [])
    check_conditions(cfg)
    check_plugin_names(cfg)
    return cfg


def write_json(path: Path, data) -> None:
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(data, indent=2) + "\n")
    tmp.replace(path)


def comma_names(option: str, flag: str, hint: str) -> list[str]:
    """A comma-separated list of names given to `flag`, each named once and none empty."""
    names = [n.strip() for n in option.split(",")]
    if not all(names) or len(set(names)) != len(names):
        raise UserError(f"{flag} {option!r}: give comma-separated names, each once ({hint})")
    return names


def detector_names(option: Optional[str]) -> Optional[list[str]]:
    """--detectors: None (all installed), "none" (an infant with R and P only) or a list."""
    if option is None:
        return None
    if option.strip().lower() == "none":
        return []
    return comma_names(option, "--detectors", "IM-event detectors, or none")


def skill_names(option: Optional[str], known, whose: str = "this infant has") -> list[str]:
    """--skills: the skills to use in the lab, among `known` (default: all of them)."""
    if option is None:
        return sorted(known)
    allowed = f"{whose} {', '.join(sorted(known))}"
    names = comma_names(option, "--skills", allowed)
    unknown = [n for n in names if n not in known]
    if unknown:
        raise UserError(f"--skills {option!r}: unknown skill {unknown[0]!r} ({allowed})")
    return names


def load_library(cfg, library: Optional[str], seed: Optional[int], store: Path, make_executor, err):
    """--library DIR|KEY, or --seed S (from the store, learned first when absent)."""
    from tooluse_cli.mind.library import SkillLibrary
    from tooluse_cli.plugins import resolve_detectors
    from tooluse_cli.progress import free_play_progress
    from tooluse_cli.store import RunStore
    from tooluse_cli.study.runner import ensure_library

    if (library is None) == (seed is None):
        raise UserError("give exactly one of --library RUN or --seed S")
    if library is not None:
        if Path(library).exists():
            return SkillLibrary.load(Path(library))
        found = RunStore(store).get_library(library)  # a key: checked as the store reads it
        if found is None:
            raise UserError(
                f"no skill library at {library}, nor under that key in the run store {store}"
            )
        return found
    with free_play_progress(
        err, cfg.learning.explore.trials, f"infant {seed} (free play)"
    ) as progress:
        lib, _ = ensure_library(
            cfg, seed, resolve_detectors(cfg, None), RunStore(store), make_executor, progress
        )
    return lib


def study_executor(cfg, executor: str, scheduler: Optional[str], workers):
    if executor == "local":
        return executor_factory(cfg, workers)
    if executor == "dask":
        if not scheduler:
            raise UserError("--executor dask needs --scheduler ADDR (e.g. tcp://127.0.0.1:8786)")
        from tooluse_cli.executors import DaskExecutor

        return lambda: DaskExecutor(cfg, scheduler)
    raise UserError(f"unknown executor {executor!r} (choose local or dask)")


def study_config(profile, config, set_, infants):
    """A study's config, checked against the installed plugins too: H2 cannot give an infant
    more skills than P, R and the installed IM-event detectors."""
    extra = [f"study.infants={infants}"] if infants is not None else []
    return check_study_config(run_config(profile, config, [*(set_ or []), *extra]))


def check_study_config(cfg):
    """UserError for a study config the installed plugins cannot serve; -> cfg."""
    from tooluse_cli.plugins import event_detectors
    from tooluse_cli.sim.world import check_conditions

    there = 2 + len(event_detectors(cfg))
    if max(cfg.study.h2_skills) > there:
        raise UserError(
            f"config: `study.h2_skills` asks for {max(cfg.study.h2_skills)} skills, but there "
            f"are {there} (P, R and the installed IM-event detectors)"
        )
    check_conditions(cfg)
    return cfg
