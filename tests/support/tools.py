"""The skip policy of the test suite, in one place.

A test may skip only because an optional tool is missing, and only through
:func:`require_tool`: every test that needs a tool asks for it by name, so
when the tool is missing all of them skip alike (none fails next to a
skipping sibling). In CI (``CI`` set in the environment) every tool is
installed, so a missing one fails the test instead of skipping it.

Test data are not optional: :func:`require_data` fails when a file is missing.

Tools (:data:`TOOLS`):

* ``gltf-validator``: Node and the npm package ``gltf-validator`` (``npm install``);
* ``mikktspace``: Node and the npm package ``mikktspace`` (the reference MikkTSpace in WebAssembly);
* ``tinygltf``: g++ with ``tiny_gltf.h`` and nlohmann-json (the independent glTF loader);
* ``DracoPy``, ``meshopt``, ``distributed``: the optional Python packages of the
  ``test`` extra (Draco decoding, the meshoptimizer reference binding, Dask).
* ``opensim``: the OpenSim 4.6 Python wheel (the independent muscle path reference).
"""

from __future__ import annotations

import functools
import importlib.util
import os
from pathlib import Path

import pytest


def _gltf_validator() -> str | None:
    from vrz_cli.io.gltf.validator import validator_unavailable

    problem = validator_unavailable()
    return None if problem is None else problem.message


def _tinygltf() -> str | None:
    from support.gltf_tools import ToolUnavailable, tinygltf_executable

    try:
        tinygltf_executable()
    except ToolUnavailable as error:
        return error.message
    return None


def _python_package(name: str, install: str):
    def missing() -> str | None:
        if importlib.util.find_spec(name) is None:
            return f"the Python package {name!r} is not installed (pip install {install})"
        return None

    return missing


def _opensim() -> str | None:
    try:
        import opensim  # noqa: F401  (the wheel's native libraries load here)
    except ImportError as error:
        return f"the OpenSim Python wheel cannot be imported ({error}; pip install opensim==4.6)"
    return None


def _mikktspace() -> str | None:
    from vrz_cli.io.gltf.validator import validator_unavailable

    problem = validator_unavailable()
    if problem is not None:
        return problem.message  # Node is missing, or the repository's node_modules
    folder = Path(__file__).resolve().parents[2] / "node_modules" / "mikktspace"
    return None if folder.is_dir() else f"{folder} is missing (run `npm ci` in the repository)"


TOOLS = {
    "gltf-validator": _gltf_validator,
    "mikktspace": _mikktspace,
    "tinygltf": _tinygltf,
    "DracoPy": _python_package("DracoPy", "DracoPy"),
    "meshopt": _python_package("meshopt", "meshopt"),
    "distributed": _python_package("distributed", "'dask[distributed]'"),
    "opensim": _opensim,
}


@functools.cache
def tool_problem(name: str) -> str | None:
    """Why tool ``name`` is missing, or None when it is installed (checked once per test run)."""
    if name not in TOOLS:
        raise KeyError(f"unknown tool {name!r}; known: {sorted(TOOLS)}")
    return TOOLS[name]()


def in_ci() -> bool:
    return bool(os.environ.get("CI"))


def require_tool(*names: str) -> None:
    """Skip the calling test when one of the tools ``names`` is missing; fail instead in CI."""
    for name in names:
        problem = tool_problem(name)
        if problem is None:
            continue
        if in_ci():
            pytest.fail(f"{name} is required in CI (CI is set): {problem}", pytrace=False)
        pytest.skip(f"{name} is not installed: {problem}")


def requires_tool(*names: str):
    """Decorator form of :func:`require_tool` (checked when the test runs, not when it is collected)."""
    def decorate(test):
        @functools.wraps(test)
        def wrapper(*args, **kwargs):
            require_tool(*names)
            return test(*args, **kwargs)

        return wrapper

    return decorate


def require_data(path: Path) -> Path:
    """``path``, failing the test when the test data file is missing (data are never a reason to skip)."""
    if not Path(path).exists():
        pytest.fail(f"test data {path} not found (the shared data are part of the test setup)", pytrace=False)
    return Path(path)
