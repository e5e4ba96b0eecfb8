"""Registration of vrz's codeless USD schemas, and their names.

The plugin (``plugInfo.json`` + ``generatedSchema.usda``) lives in
``schemas/usd/`` of the source tree and is installed as the package data of
``vrz_cli.usd_schemas``; editable installs map that package onto the source
folder, so both layouts are found the same way. Plain pxr can use the schemas
by pointing ``PXR_PLUGINPATH_NAME`` at that folder.

Registration must happen before pxr builds its schema registry (the first
``Usd.Stage`` opened, or the first ``Usd.SchemaRegistry`` call); importing
``vrz_cli`` does it.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

from pxr import Plug, Usd

HANIM_HUMANOID_API = "HAnimHumanoidAPI"
VISEME_SET_API = "VisemeSetAPI"
HANIM_SITE = "HAnimSite"
ACTION_LINE = "ActionLine"
WRAP_OBJECT = "WrapObject"
SPEECH = "Speech"
MOTION_GRAPH = "MotionGraph"

API_SCHEMAS = (HANIM_HUMANOID_API, VISEME_SET_API)
TYPED_SCHEMAS = (HANIM_SITE, ACTION_LINE, WRAP_OBJECT, SPEECH, MOTION_GRAPH)

# The schema sources of a source checkout: ``<repo>/schemas/usd``.
SOURCE_SCHEMA_DIR = Path(__file__).resolve().parents[2] / "schemas" / "usd"

_registered_dir: Path | None = None


def schema_plugin_dir() -> Path:
    """Folder holding plugInfo.json and generatedSchema.usda."""
    spec = importlib.util.find_spec("vrz_cli.usd_schemas")
    if spec is not None and spec.submodule_search_locations:
        for location in spec.submodule_search_locations:
            if (Path(location) / "plugInfo.json").is_file():
                return Path(location)
    # A source tree used without installation (PYTHONPATH=.).
    return SOURCE_SCHEMA_DIR


def register_schemas() -> Path:
    """Register the plugin with pxr once; returns its folder."""
    global _registered_dir
    if _registered_dir is not None:
        return _registered_dir
    folder = schema_plugin_dir()
    Plug.Registry().RegisterPlugins(str(folder))
    _registered_dir = folder
    return folder


def missing_schema_types() -> list[str]:
    """Schema names the USD schema registry does not know (empty when all registered)."""
    registry = Usd.SchemaRegistry()
    missing = [name for name in API_SCHEMAS if registry.FindAppliedAPIPrimDefinition(name) is None]
    missing += [name for name in TYPED_SCHEMAS if registry.FindConcretePrimDefinition(name) is None]
    return missing
