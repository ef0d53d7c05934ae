"""Broken third-party plugins, found through real entry points (a `*.dist-info` beside the
module on PYTHONPATH, as an installed distribution is): each is named and skipped with one
warning line where the command does not need it, the built-ins keep working, and a command that
needs it fails with one line naming it."""

import json
import os
import re
import subprocess
import sys
import textwrap

import pytest

pytestmark = pytest.mark.sim  # every test here runs Drake or the CLI (tests/conftest.py)

HEAD = "from tooluse_cli import hookimpl\n"
DETECTOR = HEAD + textwrap.dedent("""
    class Detector:
        name, description = "Z", "a third-party event"
        def detect(self, change):
            {detect}
    @hookimpl
    def tooluse_event_detectors(config):
        return [Detector()]
""")
BROKEN = {
    "misspelt_hook": HEAD + "@hookimpl\ndef tooluse_event_detector(config):\n    return []\n",
    "import_error": "import no_such_module_anywhere\n",
    "exits_on_import": "import sys\nsys.exit(3)\n",
    "wrong_argument": HEAD + "@hookimpl\ndef tooluse_event_detectors(cfg):\n    return []\n",
    "hook_raises": HEAD
    + "@hookimpl\ndef tooluse_lab_strategies(config):\n    raise RuntimeError('boom')\n",
    "not_a_list": HEAD + "@hookimpl\ndef tooluse_hypotheses(config):\n    return 42\n",
    "no_name": HEAD + "@hookimpl\ndef tooluse_lab_strategies(config):\n    return [object()]\n",
    "no_detect": HEAD
    + (
        "class D:\n    name, description = 'Y', 'no detect'\n"
        "@hookimpl\ndef tooluse_event_detectors(config):\n    return [D()]\n"
    ),
}


def plugin_dir(tmp_path, modules: dict[str, str], entry_names: dict[str, str] | None = None):
    """A directory that holds modules and one distribution whose entry points name them."""
    names = entry_names or {m: m for m in modules}
    for module, source in modules.items():
        (tmp_path / f"{module}.py").write_text(source)
    info = tmp_path / "broken_plugins-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: broken-plugins\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text(
        "[tooluse]\n" + "".join(f"{name} = {module}\n" for name, module in names.items())
    )
    return tmp_path


def tooluse(path, *args, timeout=120):
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(path), os.environ.get("PYTHONPATH", "")]),
        "COLUMNS": "200",
    }
    env.pop("TOOLUSE_DEBUG", None)
    return subprocess.run(
        [sys.executable, "-m", "tooluse_cli", *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=timeout,
    )


def test_each_broken_plugin_is_named_and_skipped_and_the_builtins_work(tmp_path):
    path = plugin_dir(tmp_path, BROKEN)
    out = tooluse(path, "plugins")
    assert out.returncode == 0, out.stderr
    assert "Traceback" not in out.stderr
    warnings = [line for line in out.stderr.splitlines() if line.startswith("warning: plugin")]
    # loading finds five; the three whose hook results are wrong are found when a hook is called
    for name in ("misspelt_hook", "import_error", "exits_on_import", "wrong_argument"):
        assert any(f"'{name}'" in w for w in warnings), (name, out.stderr)
        assert name in out.stdout and "skipped" in out.stdout
    for builtin in ("change_events", "planning", "trial_and_error", "hypotheses"):
        assert builtin in out.stdout
    assert "unknown hook 'tooluse_event_detector'" in out.stderr
    # A command that calls every hook: the rest are named, and it still runs.
    out = tooluse(path, "longitudinal", "--hypothesis", "h9")
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    # (h1, h2 and whatever else this environment has installed, e.g. examples/tooluse-h3)
    assert re.fullmatch(
        r"error: unknown hypothesis 'h9' \(installed: h1, h2(, \w+)*; skipped as broken: "
        r"exits_on_import, import_error, misspelt_hook, wrong_argument\)",
        lines[-1],
    ), lines[-1]
    for name, problem in (
        ("hook_raises", "raised RuntimeError: boom"),
        ("not_a_list", "returned int, not a list"),
        ("no_name", "without a name"),
    ):
        assert any(f"'{name}' skipped" in line and problem in line for line in lines), (
            name,
            out.stderr,
        )
    assert "Traceback" not in out.stderr


def test_a_plugin_reusing_a_builtin_name_is_skipped(tmp_path):
    source = HEAD + "@hookimpl\ndef tooluse_lab_strategies(config):\n    return []\n"
    path = plugin_dir(tmp_path, {"impostor": source}, {"planning": "impostor"})
    out = tooluse(path, "plugins")
    assert out.returncode == 0
    assert (
        "warning: plugin 'planning' (broken-plugins) skipped: another plugin is already called "
        "'planning'" in out.stderr
    )
    assert "tooluse_lab_strategies" in out.stdout  # the built-in planning is the one loaded


def test_a_detector_without_detect_is_skipped_and_the_others_stay(tmp_path):
    path = plugin_dir(tmp_path, {"no_detect": BROKEN["no_detect"]})
    out = tooluse(path, "explore", "--detectors", "Y")
    assert out.returncode == 2
    assert (
        "'no_detect' skipped: tooluse_event_detectors returned 'Y' without a detect() method"
        in out.stderr
    )
    assert (
        out.stderr.strip()
        .splitlines()[-1]
        .startswith("error: unknown IM-event detector 'Y' (installed: E, N, S, T, W")
    )


@pytest.mark.parametrize(
    "detect, message",
    [
        ("raise ValueError('bad mask')", "raised in detect(): ValueError: bad mask"),
        ("return [1, 2]", None),  # a non-bool: bool([1, 2]) is True, taken as a detection
    ],
)
def test_a_detector_whose_detect_raises_names_its_plugin(tmp_path, detect, message):
    from tests.settings import TINY

    path = plugin_dir(tmp_path, {"third": DETECTOR.replace("{detect}", detect)})
    sets = [a for s in TINY for a in ("--set", s)] + ["--set", "learning.explore.trials=4"]
    out = tooluse(
        path,
        "explore",
        "--detectors",
        "Z,N",
        "--store",
        str(tmp_path / "store"),
        "--workers",
        "1",
        "--json",
        *sets,
        timeout=300,
    )
    if message is None:  # truthy on every change: Z is found at the first action
        assert out.returncode == 0, out.stderr
        assert json.loads(out.stdout)["skills"]["Z"]["discovered_at_trial"] == 1
        return
    assert out.returncode == 2
    assert (
        out.stderr.strip().splitlines()[-1]
        == f"error: IM-event detector 'Z' of plugin 'third' {message}"
    )


def test_debug_switch_reraises_with_the_traceback(tmp_path):
    path = plugin_dir(tmp_path, {"import_error": BROKEN["import_error"]})
    env_path = os.pathsep.join([str(path), os.environ.get("PYTHONPATH", "")])
    out = subprocess.run(
        [sys.executable, "-m", "tooluse_cli", "plugins"],
        capture_output=True,
        text=True,
        env={**os.environ, "PYTHONPATH": env_path, "TOOLUSE_DEBUG": "1"},
        timeout=120,
    )
    assert (
        out.returncode != 0
        and "Traceback" in out.stderr
        and "no_such_module_anywhere" in out.stderr
    )


OPTIMISER = HEAD + textwrap.dedent("""
    import numpy as np
    class Bad:
        def __init__(self, theta, samples):
            self.theta, self.samples = np.asarray(theta, float), samples
        @property
        def mean(self):
            return self.theta
        def ask(self):
            {ask}
        def tell(self, costs):
            {tell}
    class Factory:
        name, description = "bad", "a broken optimiser"
        def create(self, theta, sigma, rng, samples, config):
            return Bad(theta, samples)
    @hookimpl
    def tooluse_skill_optimisers(config):
        return [Factory()]
""")
FINE = "return np.tile(self.theta, (self.samples, 1))"


@pytest.mark.parametrize(
    "ask, tell, message",
    [
        ("return np.full((self.samples, self.theta.size), np.nan)", "pass", r"ask\(\) gave NaN"),
        ("return np.zeros((self.samples, 3))", "pass", r"ask\(\) gave shape \(2, 3\), not \(2, "),
        (FINE, "raise RuntimeError('diverged')", r"raised in tell\(\): RuntimeError: diverged"),
    ],
)
def test_an_optimiser_that_returns_nan_the_wrong_shape_or_raises_is_one_error(
    tmp_path, ask, tell, message
):
    """A third-party skill optimiser's answers are checked (plugins.CheckedOptimiser): NaN, a
    wrong shape or an exception ends `explore` with one line naming it and its plugin, and no
    library is stored (broken, the check removed: a traceback, or NaN skills stored)."""
    from tests.settings import TINY

    source = OPTIMISER.replace("{ask}", ask).replace("{tell}", tell)
    path = plugin_dir(tmp_path, {"third": source})
    sets = [a for s in TINY for a in ("--set", s)]
    sets += ["--set", "learning.explore.trials=4", "--set", "learning.search.optimiser=bad"]
    store = tmp_path / "store"
    out = tooluse(path, "explore", "--detectors", "none", "--store", str(store), *sets)
    assert out.returncode == 2, out.stderr
    assert "Traceback" not in out.stderr
    last = out.stderr.strip().splitlines()[-1]
    assert re.match(r"error: skill optimiser 'bad' of plugin 'third'(:| raised)", last), last
    assert re.search(message, last), last
    assert not (store / "libraries").exists() or not any((store / "libraries").iterdir())
