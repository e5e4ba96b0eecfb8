"""The built wheel works on its own: every package, the schema plugin, the demo's samples.

The wheel is built from a copy of only what ``pyproject.toml`` names (the
package folders, ``schemas/``, ``samples/``, the README), so a file that is
used but not declared cannot slip in from the working tree or a stale
``build/`` folder. It is installed into a fresh venv that sees the
dependencies (usd-core, numpy, click …) through a ``.pth`` line naming the
interpreter's site-packages: a ``.pth`` line adds a folder without running
that folder's own ``.pth`` files, so the editable install of this source
tree stays invisible, and nothing is downloaded.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

from support.tools import require_tool

REPO = Path(__file__).resolve().parent.parent
SOURCES = ("pyproject.toml", "README.md", "vrz_cli", "schemas", "samples")
SAMPLE_FILES = ("bvh/walk_35_01.bvh", "bvh/walk_16_23.bvh", "bvh/walk_16_27.bvh", "gltf/CesiumMan.glb", "gltf/debug_robot.vrm",
                "maps/CesiumMan.toml", "muscles/hanim_loa2.toml", "SOURCES.md", "CMU_mocap_terms.txt", "VRM-Addon-for-Blender_MIT.txt")


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    source = tmp_path_factory.mktemp("source")
    for name in SOURCES:
        origin = REPO / name
        if origin.is_dir():
            shutil.copytree(origin, source / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        else:
            shutil.copy2(origin, source / name)
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(out), str(source)],
                   check=True, capture_output=True, timeout=300)
    wheels = list(out.glob("vrz-*.whl"))
    assert len(wheels) == 1
    return wheels[0]


@pytest.fixture(scope="module")
def names(wheel) -> set[str]:
    return set(zipfile.ZipFile(wheel).namelist())


def test_wheel_contains_schema_plugin_scripts_and_samples(names):
    for required in ("vrz_cli/usd_schemas/plugInfo.json", "vrz_cli/usd_schemas/generatedSchema.usda",
                     "vrz_cli/usd_schemas/schema.usda", "vrz_cli/io/gltf/js/validate.mjs", "vrz_cli/cli.py",
                     "vrz_cli/runtime/dist/index.html", "vrz_cli/runtime/dist/runtime.js"):
        assert required in names
    for sample in SAMPLE_FILES:
        assert f"vrz_cli/samples/{sample}" in names, sample


def test_every_package_and_module_is_in_the_wheel(names):
    """Each folder of vrz_cli with Python files is a package (has __init__.py), and each of its modules is shipped."""
    missing, not_packages = [], []
    for folder in sorted(path for path in (REPO / "vrz_cli").rglob("*") if path.is_dir() and path.name != "__pycache__"):
        modules = sorted(folder.glob("*.py"))
        if not modules:
            continue
        if not (folder / "__init__.py").is_file():
            not_packages.append(str(folder.relative_to(REPO)))
        missing += [str(module.relative_to(REPO)) for module in modules if str(module.relative_to(REPO)) not in names]
    missing += [f"vrz_cli/{module.name}" for module in (REPO / "vrz_cli").glob("*.py") if f"vrz_cli/{module.name}" not in names]
    assert not not_packages, f"folders with modules but no __init__.py: {not_packages}"
    assert not missing, f"not in the wheel (list the package in pyproject.toml): {missing}"


def test_installed_wheel_registers_schemas(wheel, tmp_path):
    import pxr

    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(target), str(wheel)],
                   check=True, capture_output=True)
    dependencies = Path(pxr.__file__).resolve().parent.parent
    # -S skips .pth files, so the editable install of the source tree is invisible here.
    code = ("import sys; sys.path[:0] = sys.argv[1:]; import vrz_cli; from pxr import Usd; "
            "print(vrz_cli.__file__); print(bool(Usd.SchemaRegistry().FindConcretePrimDefinition('HAnimSite')))")
    result = subprocess.run([sys.executable, "-S", "-c", code, str(target), str(dependencies)],
                            check=True, capture_output=True, text=True, cwd=tmp_path, env={**os.environ, "PYTHONPATH": ""})
    module_file, registered = result.stdout.split()
    assert module_file.startswith(str(target))
    assert registered == "True"


def test_wheel_in_a_clean_venv_runs_the_demo_and_validates_it(wheel, tmp_path):
    """``vrz demo`` in an empty folder (no validator: GLBs written after one warning), then ``vrz validate`` on all of it."""
    require_tool("gltf-validator")
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, capture_output=True, timeout=120)
    python = venv / "bin" / "python"
    site = Path(subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               check=True, capture_output=True, text=True).stdout.strip())
    # The dependencies as this interpreter sees them (its own site-packages and, from a venv with
    # system site packages, the base interpreter's), without this checkout's editable install.
    dependency_folders = dict.fromkeys([sysconfig.get_paths()["purelib"],
                                        *(entry for entry in sys.path if entry.endswith("site-packages"))])
    (site / "vrz_dependencies.pth").write_text("".join(f"{folder}\n" for folder in dependency_folders))
    subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "--no-index", "-q", str(wheel)],
                   check=True, capture_output=True, timeout=300)
    environment = {key: value for key, value in os.environ.items()
                   if key not in ("PYTHONPATH", "VRZ_SAMPLES", "VRZ_NODE_MODULES", "VRZ_NODE", "PYTHONHOME")}
    environment["PATH"] = f"{venv / 'bin'}{os.pathsep}{environment.get('PATH', '')}"
    work = tmp_path / "empty"
    work.mkdir()
    where = subprocess.run([str(python), "-c", "import sys, vrz_cli, vrz_cli.demo as d; "
                            "print(vrz_cli.__file__); print(d.samples_dir()); "
                            "print([m.__file__ for m in list(sys.modules.values()) if getattr(m, '__file__', None) and "
                            f"m.__name__.startswith('vrz_cli') and not m.__file__.startswith({str(site)!r})])"],
                           check=True, capture_output=True, text=True, cwd=work, env=environment).stdout.split("\n")
    assert where[0].startswith(str(site)) and where[1] == str(site / "vrz_cli" / "samples") and where[2] == "[]", where

    # No validator beside the venv: the demo writes its GLBs unchecked and says so once.
    environment["VRZ_NODE_MODULES"] = str(work / "no_node_modules")
    demo = subprocess.run([str(venv / "bin" / "vrz"), "demo"], capture_output=True, text=True, cwd=work, env=environment,
                          timeout=300)
    assert demo.returncode == 0, demo.stderr[-3000:]
    assert sum(line.startswith("vrz: WARNING: GLB files are written without") for line in demo.stderr.splitlines()) == 1
    out = work / "out" / "demo"
    assets = sorted(folder for folder in out.iterdir() if (folder / f"{folder.name}.usda").is_file())
    glbs = sorted(out.glob("*.glb"))
    assert len(assets) >= 8 and len(glbs) >= 6, (assets, glbs)
    # The validator of this checkout checks what the installed wheel wrote.
    environment["VRZ_NODE_MODULES"] = str(REPO / "node_modules")
    checked = subprocess.run([str(venv / "bin" / "vrz"), "validate", *map(str, assets + glbs)], capture_output=True, text=True,
                             cwd=work, env=environment, timeout=300)
    assert checked.returncode == 0, checked.stdout[-3000:] + checked.stderr[-3000:]
    assert f"{len(assets) + len(glbs)} checked: 0 errors" in checked.stderr
