"""The built wheel carries the schema plugin and registers it on import, like the editable install."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(out), str(REPO)],
                   check=True, capture_output=True)
    wheels = list(out.glob("vrz-*.whl"))
    assert len(wheels) == 1
    return wheels[0]


def test_wheel_contains_schema_plugin_and_scripts(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    for required in ("vrz_cli/usd_schemas/plugInfo.json", "vrz_cli/usd_schemas/generatedSchema.usda",
                     "vrz_cli/usd_schemas/schema.usda", "vrz_cli/io/gltf/js/validate.mjs", "vrz_cli/cli.py"):
        assert required in names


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
