"""The written contracts (tooluse_cli/protocols.py) hold for everything that implements them:
the built-in plugins, the example third-party strategy and every executor."""

import importlib.util
import inspect
from pathlib import Path

import pytest

from tooluse_cli import executors, protocols
from tooluse_cli.plugins import event_detectors, hypotheses, lab_strategies

EXAMPLE = (
    Path(__file__).parents[1]
    / "examples"
    / "tooluse-lookahead"
    / "tooluse_lookahead"
    / "__init__.py"
)


def _params(f) -> list[str]:
    return [p for p in inspect.signature(f).parameters if p != "self"]


@pytest.mark.parametrize(
    "collect, protocol, method",
    [
        (event_detectors, protocols.EventDetector, "detect"),
        (lab_strategies, protocols.LabStrategy, "learn"),
        (hypotheses, protocols.Hypothesis, "at_age"),
    ],
)
def test_builtin_plugins_meet_their_protocol(cfg, collect, protocol, method):
    items = collect(cfg)
    assert items
    for name, guarded in items.items():
        item = guarded._item  # what the plugin returned, not the guard
        assert isinstance(item, protocol), name
        assert item.name == name and isinstance(item.description, str) and item.description.strip()
        assert _params(getattr(item, method)) == _params(getattr(protocol, method)), (name, method)


def test_the_example_strategy_meets_the_protocol(cfg):
    spec = importlib.util.spec_from_file_location("tooluse_lookahead_example", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    (strategy,) = module.tooluse_lab_strategies(config=cfg)
    assert isinstance(strategy, protocols.LabStrategy)
    assert _params(strategy.learn) == _params(protocols.LabStrategy.learn)


def test_executors_meet_theirs():
    for pool in (executors.SerialExecutor, executors.LocalExecutor, executors.DaskExecutor):
        for attr in ("map", "imap_unordered", "__enter__", "__exit__"):
            assert callable(getattr(pool, attr, None)), (pool, attr)
        assert _params(pool.map)[:2] == ["fn", "items"]
    assert issubclass(executors.InWorker, protocols.TrialMap)
    assert not issubclass(executors.InWorker, protocols.Executor)  # the protocol can tell


def test_the_lab_and_the_states_load_neither_drake_nor_opencv():
    """Imagination (phases/lab.py, the planning plugin), the config and the start states
    (bodies/) are numpy: importing them must not pull in pydrake or cv2 (workers load those to
    run trials)."""
    import subprocess
    import sys

    code = (
        "import sys, tooluse_cli.phases.lab, tooluse_cli.bodies.state, tooluse_cli.phases.routes, "
        "tooluse_planning, tooluse_cli.config; "
        "print(sorted(m for m in ('pydrake', 'cv2') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"
