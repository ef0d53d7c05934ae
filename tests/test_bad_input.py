"""A corpus of bad input across every command, option, `--set` key and file argument: each must
end with one line on stderr that names what is wrong, exit 2, no traceback, within 5 s and
before any simulation starts (the executors, the World and the scene renderer refuse to run
while the corpus runs). The cases are generated from the CLI and the config schema, so a new
option or setting is covered by construction."""

from __future__ import annotations

import os
import sys
import time
import typing

import pytest
from pydantic import BaseModel

from tooluse_cli import cli
from tooluse_cli.config import Config

pytestmark = pytest.mark.sim  # every test here runs Drake or the CLI (tests/conftest.py)

COMMANDS = {
    "scene": [],
    "explore": [],
    "test-lab": ["--seed", "0"],
    "longitudinal": [],
    "compare": [],
}


class SimulationStarted(BaseException):
    """Raised by the guards: bad input got as far as running something."""


def leaf_keys(model: type[BaseModel], prefix: str = "") -> list[str]:
    """Every setting's dotted key, the condition tables' entries included."""
    keys = []
    for name, field in model.model_fields.items():
        ann = field.annotation
        if isinstance(ann, type) and issubclass(ann, BaseModel):
            keys += leaf_keys(ann, f"{prefix}{name}.")
        elif typing.get_origin(ann) is dict:
            keys += [
                f"{prefix}{name}.close.posture_deg",
                f"{prefix}{name}.close.toy_xy",
                f"{prefix}{name}",
            ]
        else:
            keys.append(prefix + name)
    return keys


def set_cases() -> list[tuple[str, list[str]]]:
    cases = []
    commands = list(COMMANDS)
    for k, key in enumerate(leaf_keys(Config)):
        for value in ("nan", "1e300", '"zzz"', "-inf"):
            cmd = commands[(k + len(cases)) % len(commands)]
            cases.append((f"--set {key}={value}", [cmd, *COMMANDS[cmd], "--set", f"{key}={value}"]))
        misspelt = key[:-1] + "_"
        cases.append((f"--set {misspelt}", ["scene", "--set", f"{misspelt}=1"]))
    cases += [
        (f"--set {s}", ["explore", "--set", s])
        for s in (
            "novalue",
            "=3",
            "physics",
            "physics.=1",
            "physics.time_step.x=1",
            "nosuchsection.x=1",
        )
    ]
    return cases


def option_cases(tmp: str) -> list[tuple[str, list[str]]]:
    bad_ints = ["-1", "x", "1.5", "99999999999999999999", "", "nan"]
    cases = []
    int_options = {
        "explore": ["--seed", "--reliability-runs", "--workers"],
        "test-lab": ["--seed", "--sequences", "--tests", "--workers"],
        "longitudinal": ["--infants", "--first-seed", "--workers"],
        "compare": ["--infants", "--first-seed", "--workers"],
    }
    for cmd, options in int_options.items():
        for opt in options:
            for v in bad_ints:
                cases.append((f"{cmd} {opt} {v!r}", [cmd, opt, v]))
    cases += [
        (f"{cmd} {opt} 0", [cmd, opt, "0"])
        for cmd, opt in [
            ("test-lab", "--tests"),
            ("longitudinal", "--infants"),
            ("compare", "--infants"),
            ("explore", "--workers"),
        ]
    ]
    cases += [
        (f"{cmd} --infants 1000000000", [cmd, "--infants", "1000000000"])
        for cmd in ("longitudinal", "compare")
    ]
    for cmd in COMMANDS:
        cases += [
            (f"{cmd} --bogus", [cmd, "--bogus"]),
            (f"{cmd} extra argument", [cmd, "surplus"]),
            (f"{cmd} --profile fast", [cmd, "--profile", "fast"]),
            (f"{cmd} --profile ''", [cmd, "--profile", ""]),
            (f"{cmd} --config missing", [cmd, "--config", f"{tmp}/missing.toml"]),
            (f"{cmd} --config ''", [cmd, "--config", ""]),
            (f"{cmd} --set (no value)", [cmd, "--set"]),
        ]
        if cmd != "scene":
            cases += [
                (f"{cmd} --store ''", [cmd, *COMMANDS[cmd], "--store", ""]),
                (f"{cmd} --store=", [cmd, *COMMANDS[cmd], "--store="]),
                (f"{cmd} --store a file", [cmd, *COMMANDS[cmd], "--store", f"{tmp}/plain.txt"]),
            ]
        cases.append(
            (f"{cmd} --out a file's child", [cmd, *COMMANDS[cmd], "--out", f"{tmp}/plain.txt/sub"])
        )
    cases += [
        ("no such command", ["fly"]),
        ("explore --detectors ''", ["explore", "--detectors", ""]),
        ("explore --detectors ,", ["explore", "--detectors", ","]),
        ("explore --detectors N,,E", ["explore", "--detectors", "N,,E"]),
        ("explore --detectors N,N", ["explore", "--detectors", "N,N"]),
        ("explore --detectors Q", ["explore", "--detectors", "Q"]),
        ("explore --detectors n (case)", ["explore", "--detectors", "n"]),
        ("test-lab no library", ["test-lab"]),
        ("test-lab seed and library", ["test-lab", "--seed", "0", "--library", "x"]),
        ("test-lab --library missing", ["test-lab", "--library", f"{tmp}/nolib"]),
        ("test-lab --library a file", ["test-lab", "--library", f"{tmp}/plain.txt"]),
        ("test-lab --library empty dir", ["test-lab", "--library", f"{tmp}/emptydir"]),
        ("test-lab --library ''", ["test-lab", "--library", ""]),
        ("test-lab --condition up", ["test-lab", "--seed", "0", "--condition", "up"]),
        ("test-lab --condition ''", ["test-lab", "--seed", "0", "--condition", ""]),
        ("test-lab --strategy zz", ["test-lab", "--seed", "0", "--strategy", "zz"]),
        ("test-lab --strategy ''", ["test-lab", "--seed", "0", "--strategy", ""]),
        ("test-lab --skills Q", ["test-lab", "--seed", "0", "--skills", "Q"]),
        ("test-lab --skills P,,R", ["test-lab", "--seed", "0", "--skills", "P,,R"]),
        ("test-lab --skills R,R", ["test-lab", "--seed", "0", "--skills", "R,R"]),
        ("test-lab --skills ''", ["test-lab", "--seed", "0", "--skills", ""]),
        ("longitudinal --hypothesis h9", ["longitudinal", "--hypothesis", "h9"]),
        ("longitudinal --hypothesis ''", ["longitudinal", "--hypothesis", ""]),
        ("longitudinal --strategy zz", ["longitudinal", "--strategy", "zz"]),
        ("longitudinal --executor zz", ["longitudinal", "--executor", "zz"]),
        ("longitudinal dask without scheduler", ["longitudinal", "--executor", "dask"]),
        ("compare --executor zz", ["compare", "--executor", "zz"]),
        ("compare dask without scheduler", ["compare", "--executor", "dask"]),
        ("compare designs not h:s", ["compare", "--set", 'study.designs=["h1"]']),
        (
            "compare designs unknown hypothesis",
            ["compare", "--set", 'study.designs=["h7:planning"]'],
        ),
        ("compare designs unknown strategy", ["compare", "--set", 'study.designs=["h1:guess"]']),
        ("compare one age", ["compare", "--set", "study.ages=[14]"]),
        ("compare sequences per age", ["compare", "--set", "study.h1_sequences=[0, 50]"]),
        ("far condition close", ["test-lab", "--seed", "0", "--set", "lab_far_condition=close"]),
        (
            "far condition unknown",
            ["test-lab", "--seed", "0", "--set", "lab_far_condition=far_away"],
        ),
        ("a condition not a table", ["explore", "--set", "conditions.close=3"]),
        (
            "posture outside Table I",
            ["explore", "--set", "conditions.close.posture_deg=[0, 0, 0, 0, 0, 0, 90]"],
        ),
        ("posture too short", ["explore", "--set", "conditions.close.posture_deg=[0, 0]"]),
        ("store check: no store", ["store", "check", "--store", f"{tmp}/nostore"]),
        ("store forget: no key", ["store", "forget"]),
        ("store forget: no store", ["store", "forget", "abc", "--store", f"{tmp}/nostore"]),
        ("store: unknown subcommand", ["store", "mend"]),
        ("verify: no --against", ["verify", f"{tmp}/plain.txt"]),
        ("verify: missing run", ["verify", f"{tmp}/none.json", "--against", f"{tmp}/plain.txt"]),
        ("verify: not json", ["verify", f"{tmp}/plain.txt", "--against", f"{tmp}/plain.txt"]),
        (
            "verify: a directory without a summary",
            ["verify", f"{tmp}/emptydir", "--against", f"{tmp}/emptydir"],
        ),
        ("verify: a FIFO", ["verify", f"{tmp}/fifo", "--against", f"{tmp}/fifo"]),
        ("verify: negative tolerance", ["verify", "a", "--against", "b", "--tolerance", "-1"]),
        ("verify: nan tolerance", ["verify", "a", "--against", "b", "--tolerance", "nan"]),
        ("compare --check --bogus", ["compare", "--check", "--bogus"]),
        ("replay: neither --skill nor --lab", ["replay", "--seed", "0"]),
        ("replay: both", ["replay", "--seed", "0", "--skill", "R", "--lab"]),
        (
            "replay: unknown condition",
            ["replay", "--seed", "0", "--skill", "R", "--condition", "moon"],
        ),
        (
            "replay --lab: a hooked start",
            ["replay", "--seed", "0", "--lab", "--condition", "south_2"],
        ),
        ("replay --lab: unknown strategy", ["replay", "--seed", "0", "--lab", "--strategy", "zz"]),
        ("replay: unknown skill", ["replay", "--library", f"{tmp}/nolib", "--skill", "Q"]),
        ("an unknown holding event", ["explore", "--set", 'learning.event.holding=["Q"]']),
        ("hue out of range", ["scene", "--set", "perception.toy.hue=[200, 8]"]),
        ("hue not a pair", ["scene", "--set", "perception.toy.hue=5"]),
        ("camera too large", ["scene", "--set", "camera.width=100000"]),
    ]
    return cases


def file_cases(tmp: str) -> list[tuple[str, list[str]]]:
    configs = {
        "not_utf8.toml": b"\xff\xfe[learning]\n",
        "not_toml.toml": b"[learning\nx = ",
        "unknown.toml": b"[learning]\nexplore_trails = 3\n",
        "wrong_type.toml": b"[lab]\ntests = 'ten'\n",
        "nan.toml": b"[lab]\nbeta_q = nan\n",
        "deep.toml": b"[lab.tests.x.y]\nz = 1\n",
        "section_not_table.toml": b"learning = 3\n",
        "binary.toml": bytes(range(256)),
    }
    csvs = {
        "bad_header.csv": b"a,b,c\n1,2,3\n",
        "bad_row.csv": b"design,age_months,condition,success,se,infant\n"
        b"cross_section,fourteen,far,0.5,,\n",
        "success_2.csv": b"design,age_months,condition,success,se,infant\n"
        b"cross_section,14,far,2,,\n",
        "nan.csv": b"design,age_months,condition,success,se,infant\ncross_section,14,far,nan,,\n",
        "se_inf.csv": b"design,age_months,condition,success,se,infant\n"
        b"cross_section,14,far,0.5,inf,\n",
        "design.csv": b"design,age_months,condition,success,se,infant\ncrosswise,14,far,0.5,,\n",
        "no_infant.csv": b"design,age_months,condition,success,se,infant\n"
        b"longitudinal,14,far,0.5,,\n",
        "not_utf8.csv": b"\xff\xfe\x00d\x00",
        "empty.csv": b"",
        "age.csv": b"design,age_months,condition,success,se,infant\n"
        b"cross_section,99999,far,0.5,,\n",
    }
    cases = []
    for name, data in configs.items():
        (tmp_file := os.path.join(tmp, name)) and open(tmp_file, "wb").write(data)
        for cmd in COMMANDS:
            cases.append((f"{cmd} --config {name}", [cmd, *COMMANDS[cmd], "--config", tmp_file]))
    for cmd in COMMANDS:
        cases += [
            (f"{cmd} --config a directory", [cmd, "--config", tmp]),
            (f"{cmd} --config a FIFO", [cmd, "--config", os.path.join(tmp, "fifo")]),
        ]
    for name, data in csvs.items():
        open(os.path.join(tmp, name), "wb").write(data)
        cases.append(
            (f"compare --infant-data {name}", ["compare", "--infant-data", os.path.join(tmp, name)])
        )
    cases += [
        ("compare --infant-data a directory", ["compare", "--infant-data", tmp]),
        ("compare --infant-data a FIFO", ["compare", "--infant-data", os.path.join(tmp, "fifo")]),
        (
            "compare --infant-data missing",
            ["compare", "--infant-data", os.path.join(tmp, "none.csv")],
        ),
    ]
    return cases


@pytest.fixture(scope="module")
def corpus(tmp_path_factory):
    tmp = str(tmp_path_factory.mktemp("bad"))
    open(os.path.join(tmp, "plain.txt"), "w").write("not a directory")
    os.mkdir(os.path.join(tmp, "emptydir"))
    os.mkfifo(os.path.join(tmp, "fifo"))
    return tmp, set_cases() + option_cases(tmp) + file_cases(tmp)


def run(argv, monkeypatch, capsys):
    monkeypatch.setattr(sys, "argv", ["tooluse", *argv])
    t0 = time.perf_counter()
    try:
        cli.main()
        code = 0
    except SystemExit as exc:
        code = exc.code
    return code, capsys.readouterr().err, time.perf_counter() - t0


def test_every_bad_input_is_one_line_and_exit_2(corpus, monkeypatch, capsys, tmp_path):
    from tooluse_cli import executors, scene_pictures
    from tooluse_cli.sim import world

    def refuse(*args, **kwargs):
        raise SimulationStarted()

    for target, name in (
        (executors.LocalExecutor, "__init__"),
        (executors.SerialExecutor, "__init__"),
        (world.World, "__init__"),
        (scene_pictures, "render_scene"),
    ):
        monkeypatch.setattr(target, name, refuse)
    monkeypatch.chdir(tmp_path)  # the default store and output folders land here
    tmp, cases = corpus
    failures = []
    for label, argv in cases:
        try:
            code, err, seconds = run(argv, monkeypatch, capsys)
        except SimulationStarted:
            failures.append(f"{label}: got as far as a simulation")
            continue
        lines = err.strip().splitlines()
        if code != 2 or len(lines) != 1 or not lines[0].startswith("error: ") or seconds > 5:
            failures.append(f"{label}: exit {code}, {seconds:.1f} s, stderr {err.strip()[-300:]!r}")
    with capsys.disabled():
        print(f"\n{len(cases)} bad inputs, {len(cases) - len(failures)} rejected as they should be")
    assert len(cases) >= 300
    assert not failures, "\n".join(failures)


def test_usage_errors_need_no_click():
    """The README's install has no `click` (Typer 0.29 vendors its own): with click made
    unimportable, a bad option is still one line and exit 2."""
    import subprocess

    code = (
        "import sys; sys.modules['click'] = None; sys.argv = ['tooluse', 'explore', '--seed', "
        "'-1']; "
        "from tooluse_cli.cli import main; main()"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.returncode == 2 and out.stderr.strip().splitlines() == [
        "error: Invalid value for '--seed': Input should be greater than or equal to 0 "
        "(see 'tooluse explore --help')"
    ], out.stderr
