"""Shared fixtures of the Python binding's tests (run by CTest: tests/python/CMakeLists.txt).

Environment (set by CTest): PYTHONPATH = the build tree's python/ folder; RFTAXIS_CLI = the built
`rftaxis` binary (the tests compare the binding with it); RFTAXIS_SOURCE_DIR; RFTAXIS_BUILD_DIR.
"""

import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("RFTAXIS_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))


def _cli_path() -> str:
    cli = os.environ.get("RFTAXIS_CLI")
    if not cli or not os.path.exists(cli):
        pytest.fail("RFTAXIS_CLI must name the built rftaxis binary (run these tests through ctest)")
    return cli


class Cli:
    """Runs the built `rftaxis` binary."""

    def __init__(self, path: str):
        self.path = path

    def run(self, *args, check=True) -> subprocess.CompletedProcess:
        r = subprocess.run([self.path, *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"rftaxis {' '.join(map(str, args))}: exit {r.returncode}\n{r.stderr}")
        return r

    def json(self, *args):
        return json.loads(self.run(*args).stdout)


@pytest.fixture(scope="session")
def cli() -> Cli:
    return Cli(_cli_path())


@pytest.fixture(scope="session")
def source_dir() -> pathlib.Path:
    return SOURCE_DIR


@pytest.fixture(scope="session")
def shared_dir() -> pathlib.Path:
    d = SOURCE_DIR.parent / "shared"
    if not (d / "data").is_dir():
        pytest.fail(f"{d}/data is missing: the tests read real captures and surveys from ../shared (README.md)")
    return d


@pytest.fixture(scope="session")
def open_space(source_dir) -> pathlib.Path:
    """A quick 2-D scenario (no walls, no multipath)."""
    return source_dir / "examples" / "open_space.yaml"
