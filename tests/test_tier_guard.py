"""The fast tier's guard (tests/conftest.py) on tests made for it, run in a subprocess so that
this test itself does not load pydrake."""

from pathlib import Path

pytest_plugins = ["pytester"]

CONFTEST = (Path(__file__).parent / "conftest.py").read_text()
THROUGH_A_FIXTURE = """
import pytest


@pytest.fixture(scope="session")
def drake_world():
    import pydrake.systems.framework  # noqa: F401  (what World does)
    return object()


def test_numpy_only(drake_world):
    assert drake_world is not None


@pytest.mark.sim
def test_marked(drake_world):
    assert drake_world is not None
"""


def test_an_unmarked_test_that_loads_pydrake_through_a_session_fixture_fails(pytester):
    pytester.makeconftest(CONFTEST)
    pytester.makepyfile(test_guarded=THROUGH_A_FIXTURE)
    result = pytester.runpytest_subprocess("-p", "no:cacheprovider", "-k", "numpy_only")
    result.assert_outcomes(passed=1, errors=1)
    result.stdout.fnmatch_lines(["*this test loaded pydrake: mark it `sim`*"])
    marked = pytester.runpytest_subprocess("-p", "no:cacheprovider", "-k", "marked")
    marked.assert_outcomes(passed=1)
