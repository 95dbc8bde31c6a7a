"""The package itself: install into a prefix, import from there; docstrings and type stubs; the example."""

import ast
import importlib.util
import os
import pathlib
import subprocess
import sys

import pytest

import rftaxis
from rftaxis import _rftaxis


def test_cmake_install_puts_an_importable_package_into_site_packages(tmp_path):
    build = os.environ.get("RFTAXIS_BUILD_DIR")
    cmake = os.environ.get("RFTAXIS_CMAKE", "cmake")
    if not build:
        pytest.fail("RFTAXIS_BUILD_DIR must name the build tree (run these tests through ctest)")
    subprocess.run([cmake, "--install", build, "--component", "python", "--prefix", str(tmp_path)], check=True,
                   capture_output=True)
    v = sys.version_info
    site = tmp_path / "lib" / f"python{v.major}.{v.minor}" / "site-packages"
    pkg = site / "rftaxis"
    for f in ("__init__.py", "_rftaxis.pyi", "py.typed"):
        assert (pkg / f).is_file(), f
    assert list(pkg.glob("_rftaxis*.so")), "the extension module is not installed"
    code = "import rftaxis; print(rftaxis.__file__); print(rftaxis.Scenario.default().algorithm)"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path,
                       env={**os.environ, "PYTHONPATH": str(site)})
    assert r.returncode == 0, r.stderr
    where, algorithm = r.stdout.split()
    assert pathlib.Path(where).resolve() == (pkg / "__init__.py").resolve()
    assert algorithm == rftaxis.Scenario.default().algorithm


def public(names):
    return {n for n in names if not n.startswith("__")}


def test_stubs_cover_the_compiled_module():
    stub = pathlib.Path(_rftaxis.__file__).with_name("_rftaxis.pyi")
    tree = ast.parse(stub.read_text())
    declared = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    assert public(dir(_rftaxis)) == declared
    for cls in tree.body:
        if isinstance(cls, ast.ClassDef) and cls.name in ("Scenario", "Field"):
            members = {n.name for n in cls.body if isinstance(n, ast.FunctionDef)}
            assert public(n for n in dir(getattr(_rftaxis, cls.name)) if not n.startswith("_")) == members, cls.name


def test_every_public_name_has_a_docstring():
    for name in rftaxis.__all__:
        obj = getattr(rftaxis, name)
        assert obj.__doc__ and obj.__doc__.strip(), name
    for cls in (rftaxis.Scenario, rftaxis.Field):
        for m in ("load", "from_yaml", "with_overrides", "to_yaml", "field") if cls is rftaxis.Scenario else (
                "mean_dbm", "received_dbm"):
            assert getattr(cls, m).__doc__.strip(), f"{cls.__name__}.{m}"


def test_window_sweep_example(source_dir, tmp_path):
    script = source_dir / "examples" / "python" / "window_sweep.py"
    png = tmp_path / "sweep.png"
    r = subprocess.run([sys.executable, str(script), "--scenario", str(source_dir / "examples" / "open_space.yaml"),
                        "--windows", "3", "6", "--runs", "2", "--threads", "1", "--out", str(png)],
                       capture_output=True, text=True)
    # install-deps.sh installs matplotlib, so the example runs for real (issue 26); without it the
    # example exits 2 saying so, and this test fails rather than passing on that path.
    assert importlib.util.find_spec("matplotlib") is not None, "matplotlib missing: run scripts/install-deps.sh"
    assert r.returncode == 0, r.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sum(line.startswith("window ") for line in r.stdout.splitlines()) == 2
