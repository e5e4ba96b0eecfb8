"""The codeless schema plugin: registration, agreement with its source, plain-pxr use."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import vrz_cli
from vrz_cli.usd import schemagen
from vrz_cli.usd.schemas import API_SCHEMAS, TYPED_SCHEMAS, missing_schema_types, schema_plugin_dir


def test_generated_files_agree_with_schema_source():
    folder = schemagen.default_schema_dir()
    generated_text, plug_info_text = schemagen.generate(folder / "schema.usda")
    assert (folder / "generatedSchema.usda").read_text() == generated_text
    assert (folder / "plugInfo.json").read_text() == plug_info_text


def test_every_source_class_is_registered_as_a_type():
    from pxr import Sdf

    folder = schemagen.default_schema_dir()
    source = Sdf.Layer.FindOrOpen(str(folder / "schema.usda"))
    classes = {prim.name for prim in source.rootPrims if prim.name != "GLOBAL"}
    assert classes == set(API_SCHEMAS) | set(TYPED_SCHEMAS)
    types = json.loads((folder / "plugInfo.json").read_text())["Plugins"][0]["Info"]["Types"]
    assert {entry["alias"]["UsdSchemaBase"] for entry in types.values()} == classes


def test_schema_registry_knows_every_type_and_api():
    from pxr import Usd

    assert missing_schema_types() == []
    registry = Usd.SchemaRegistry()
    site = registry.FindConcretePrimDefinition("HAnimSite")
    assert "hanim:offset" in site.GetPropertyNames()
    assert "xformOpOrder" in site.GetPropertyNames(), "inherited Xformable properties are flattened in"
    humanoid = registry.FindAppliedAPIPrimDefinition("HAnimHumanoidAPI")
    assert {"hanim:joints", "hanim:loa", "hanim:version", "hanim:segments", "hanim:lowerLimits", "hanim:stiffness"} <= set(
        humanoid.GetPropertyNames()
    )
    assert "muscle:origin" in registry.FindConcretePrimDefinition("ActionLine").GetPropertyNames()
    assert "viseme:targets" in registry.FindAppliedAPIPrimDefinition("VisemeSetAPI").GetPropertyNames()
    assert "speech:audio" in registry.FindConcretePrimDefinition("Speech").GetPropertyNames()
    assert "graph:edgeCosts" in registry.FindConcretePrimDefinition("MotionGraph").GetPropertyNames()


def test_apis_apply_only_where_they_belong():
    from pxr import Usd

    stage = Usd.Stage.CreateInMemory()
    root = stage.DefinePrim("/Root", "SkelRoot")
    mesh = stage.DefinePrim("/Root/Mesh", "Mesh")
    assert root.CanApplyAPI("HAnimHumanoidAPI")
    assert not root.CanApplyAPI("VisemeSetAPI")
    assert mesh.CanApplyAPI("VisemeSetAPI")
    assert root.ApplyAPI("HAnimHumanoidAPI")
    assert root.GetAttribute("hanim:version").Get() == "2.0"
    site = stage.DefinePrim("/Root/skull_tip", "HAnimSite")
    assert site.IsA(Usd.Typed)
    assert site.GetAttribute("hanim:siteKind").Get() == "endEffector"


def test_registration_on_plain_import_in_fresh_process():
    code = "import vrz_cli; from pxr import Usd; s = Usd.Stage.CreateInMemory(); p = s.DefinePrim('/S', 'HAnimSite'); print(bool(Usd.SchemaRegistry().FindConcretePrimDefinition('HAnimSite')), p.GetAttribute('hanim:joint').IsValid())"
    output = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert output == ["True", "True"]


def test_plain_pxr_uses_the_plugin_through_env_var():
    code = "from pxr import Usd; print(bool(Usd.SchemaRegistry().FindConcretePrimDefinition('MotionGraph')))"
    env = {**os.environ, "PXR_PLUGINPATH_NAME": str(schema_plugin_dir())}
    output = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env).stdout.strip()
    assert output == "True"
    without = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                             env={k: v for k, v in os.environ.items() if k != "PXR_PLUGINPATH_NAME"}).stdout.strip()
    assert without == "False", "the check can fail: without the plugin path the type is unknown"
