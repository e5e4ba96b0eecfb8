"""The layered humanoid asset: one USD layer per functional entity.

An asset is a folder::

    walk/
      walk.usda          root layer: defaultPrim /Walk (SkelRoot), stage metadata, sublayers
      skeleton.usda      H-Anim skeleton, segments, sites
      motion.usda|usdc   SkelAnimation clips
      integument.usda    skin meshes, blend shapes, viseme set
      musculature.usda   action lines
      speech.usda        audio-visual speech
      graph.usda         motion graphs

A step opens the asset and gets a :class:`View` (read access to the composed
stage, plus what changed since it last looked, from ``Usd.Notice.ObjectsChanged``)
and a :class:`Controller` for its own entity (the stage's EditTarget is that
layer; committing refuses if any other layer was touched). Every save is
atomic: a temporary file in the same folder, then ``os.replace``. A new asset
is assembled in a hidden staging folder and renamed into place, so a failed
step leaves either the previous asset or nothing.

What counts as an asset, and which output folders may be written or replaced,
is :mod:`vrz_cli.usd.asset_folder`; opening and writing single layer files is
:mod:`vrz_cli.usd.layer_files`.

Time: every layer carries the asset's ``timeCodesPerSecond`` so sublayers are
never retimed; samples are authored at integer time codes = frames.
"""

from __future__ import annotations

import contextlib
import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterator

from pxr import Sdf, Tf, Usd, UsdGeom

from vrz_cli.core.names import make_identifier
from vrz_cli.core.parallel import local_workers, shared_map
from vrz_cli.io.atomic import named_path
from vrz_cli.errors import BadDataError, LayerPermissionError, UsageError
from vrz_cli.usd.asset_folder import ASSET_MARKER, ENTITIES, LAYER_FORMATS, move_into_place, new_output
from vrz_cli.usd.layer_files import export_layer, open_layer_file, printable_path, quiet_usd, tf_message

# Sublayer order is strongest first; entities author disjoint prims and
# properties, so the order only matters for accidental overlaps.
_SUBLAYER_ORDER = ("speech", "graph", "motion", "musculature", "integument", "skeleton")
# Above this many joint samples (frames × joints) motion is stored as crate:
# text layers of that size are slow to write and read and several MB large.
USDC_THRESHOLD = 50_000
# Meshes with more values than this (point and blend-shape offset components)
# go into a crate integument layer: as text they run to tens of MB and parse slowly.
INTEGUMENT_USDC_VALUES = 300_000
MOTION_LAYER_FORMATS = ("auto", *LAYER_FORMATS)
"""Values of a step's ``layer_format`` for its motion layer: auto, usda or usdc."""


def motion_layer_format(layer_format: str, samples: int) -> str:
    """``usda`` or ``usdc`` for a motion layer of ``samples`` joint samples (frames × joints).

    ``layer_format`` is ``usda``, ``usdc`` or ``auto`` (crate above
    :data:`USDC_THRESHOLD` samples).
    """
    if layer_format in LAYER_FORMATS:
        return layer_format
    if layer_format != "auto":
        raise UsageError(f"layer_format must be usda, usdc or auto, got {layer_format!r}", parameters=("layer_format",))
    return "usdc" if samples > USDC_THRESHOLD else "usda"


def prim_name_for(name: str) -> str:
    """The defaultPrim name for an asset name: a valid identifier, first letter upper case."""
    identifier = make_identifier(name, "Humanoid_")
    return identifier[0].upper() + identifier[1:]


def _link_or_copy(source: str, destination: str) -> None:
    """Hard-link a file into a derived asset, copying across file systems."""
    try:
        os.link(source, destination)
    except OSError:
        shutil.copy2(source, destination)


@dataclass
class ChangeSet:
    """Paths reported by USD change notices since a view last looked.

    ``resynced`` are prims (or properties) added, removed or restructured;
    ``changed`` are property paths whose values or metadata changed.
    """

    resynced: set = field(default_factory=set)
    changed: set = field(default_factory=set)

    def __bool__(self) -> bool:
        return bool(self.resynced or self.changed)

    def prim_paths(self) -> set:
        return {path.GetPrimPath() for path in self.resynced | self.changed}

    def attribute_paths(self) -> set:
        return {path for path in self.resynced | self.changed if path.IsPropertyPath()}


class View:
    """Read access to the composed stage plus change tracking.

    The view listens to ``Usd.Notice.ObjectsChanged`` on its stage.
    :meth:`changes` returns what changed since the previous call (or since the
    view was made) and starts a new interval.
    """

    def __init__(self, stage) -> None:
        self._stage = stage
        self._pending = ChangeSet()
        self._listener = Tf.Notice.Register(Usd.Notice.ObjectsChanged, self._on_objects_changed, stage)

    def _on_objects_changed(self, notice, sender) -> None:
        self._pending.resynced.update(notice.GetResyncedPaths())
        self._pending.changed.update(notice.GetChangedInfoOnlyPaths())

    @property
    def stage(self):
        return self._stage

    @property
    def default_prim(self):
        return self._stage.GetDefaultPrim()

    def changes(self) -> ChangeSet:
        result, self._pending = self._pending, ChangeSet()
        return result

    def close(self) -> None:
        if self._listener is not None:
            self._listener.Revoke()
            self._listener = None


class Controller:
    """Writes of one step, confined to its entity layer.

    Use as a context manager: on normal exit the layer is saved atomically,
    after checking that no other layer of the stage was modified; on an
    exception the in-memory edits are discarded and nothing is written.
    """

    def __init__(self, asset: "Asset", entity: str) -> None:
        self._asset = asset
        self.entity = entity
        self.layer = asset.layer(entity)
        self._stage = asset.stage
        self._touched_layers: set[str] = set()
        # Sdf change notices name every layer edited while this controller is
        # open, whatever API did the edit.
        self._listener = Tf.Notice.RegisterGlobally(Sdf.Notice.LayersDidChange, self._on_layers_changed)
        self._previous_target = self._stage.GetEditTarget()
        self._stage.SetEditTarget(Usd.EditTarget(self.layer))

    def _on_layers_changed(self, notice, sender) -> None:
        self._touched_layers.update(layer.identifier for layer in notice.GetLayers())

    @property
    def stage(self):
        """The composed stage, with its EditTarget on this controller's layer."""
        return self._stage

    def edit_target_for(self, entity: str):
        """The EditTarget for ``entity``; any entity but this controller's is refused."""
        if entity != self.entity:
            raise LayerPermissionError(
                f"step owning layer {self.entity!r} may not write layer {entity!r}", where=self._asset.layer_path(entity)
            )
        return Usd.EditTarget(self.layer)

    def commit(self) -> None:
        # Only the asset's own files count: notices also name anonymous layers
        # of other stages in the process, and the session layer is never saved.
        asset_layers = {layer.identifier for layer in self._asset.all_layers() if not layer.anonymous}
        foreign = sorted((self._touched_layers & asset_layers) - {self.layer.identifier})
        if foreign:
            self.discard()
            for identifier in foreign:
                layer = self._asset.find_layer(identifier)
                if layer is not None:
                    layer.Reload(force=True)
            raise LayerPermissionError(
                f"step owning layer {self.entity!r} wrote to another layer", where=os.path.basename(foreign[0])
            )
        export_layer(self.layer, self._asset.layer_path(self.entity))
        self._restore_target()

    def discard(self) -> None:
        """Throw away unsaved edits of this layer."""
        if self.layer.dirty:
            if Path(self.layer.realPath or "").is_file():
                self.layer.Reload(force=True)
            else:
                self.layer.Clear()
        self._restore_target()

    def _restore_target(self) -> None:
        if self._listener is not None:
            self._listener.Revoke()
            self._listener = None
        with contextlib.suppress(Exception):
            self._stage.SetEditTarget(self._previous_target)

    def __enter__(self) -> "Controller":
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.commit()
        else:
            self.discard()


@dataclass(frozen=True)
class StageSettings:
    """Stage metadata of a new asset.

    ``meters_per_unit``: length of one stage unit in metres; ``up_axis``: "Y"
    or "Z"; ``time_codes_per_second`` = ``frames_per_second``: samples are one
    per time code.
    """

    up_axis: str = "Y"
    meters_per_unit: float = 1.0
    time_codes_per_second: float = 60.0
    motion_format: str = "usda"


def _set_layer_time_metadata(layer, time_codes_per_second: float) -> None:
    layer.timeCodesPerSecond = time_codes_per_second
    layer.framesPerSecond = time_codes_per_second


class Asset:
    """An open layered asset. Use :meth:`open` or :meth:`create`."""

    def __init__(self, root_path: Path, only: tuple[str, ...] | None = None) -> None:
        self.root_path = Path(root_path)
        self.folder = self.root_path.parent
        self.name = self.root_path.stem
        if only:
            # Compose only these children of the default prim: a step that needs
            # the skeleton of a large character need not compose its meshes.
            root_layer = Sdf.Layer.FindOrOpen(str(self.root_path))
            if root_layer is None or not root_layer.defaultPrim:
                raise BadDataError("not a vrz asset root layer (no defaultPrim)", where=self.root_path)
            mask = Usd.StagePopulationMask([Sdf.Path(f"/{root_layer.defaultPrim}/{name}") for name in only])
            self.stage = Usd.Stage.OpenMasked(str(self.root_path), mask)
        else:
            self.stage = Usd.Stage.Open(str(self.root_path))
        if self.stage is None:
            raise BadDataError("not a USD file", where=self.root_path)
        self._layer_files = self._read_sublayers()

    # -- opening -----------------------------------------------------------
    @staticmethod
    def resolve_root(path: str | os.PathLike) -> Path:
        """The root layer of an asset given its folder or its root file."""
        path = Path(path)
        if path.is_dir():
            candidate = path / f"{path.name}.usda"
            if candidate.is_file():
                return candidate
            roots = sorted(p for p in path.glob("*.usda") if p.stem not in ENTITIES)
            if len(roots) == 1:
                return roots[0]
            raise UsageError("folder is not a vrz asset (no <name>.usda root layer)", where=path)
        if not path.exists():
            raise UsageError("no such file or folder", where=path)
        return path

    @classmethod
    def open_many(cls, paths, *, workers: int | None = None) -> list["Asset"]:
        """:meth:`open` of every path, in order, on up to ``workers`` threads (default :func:`local_workers`).

        Sdf's parser releases the GIL, so two threads read a library of text
        layers in about half the time. The first path that fails (in order) raises its error.
        """
        return shared_map(cls.open, list(paths), local_workers() if workers is None else workers, processes=False)

    @classmethod
    def open(cls, path: str | os.PathLike, *, only: tuple[str, ...] | None = None) -> "Asset":
        """Open an asset; ``only`` names the default prim's children to compose (all when None)."""
        if printable_path(path) != os.fspath(path):
            raise BadDataError("cannot open layer: USD refuses paths with control characters", where=printable_path(path))
        root = cls.resolve_root(path)
        where = printable_path(root)
        # A root layer the kernel will not let us read is a permission error (exit 2),
        # not bad data; non-blocking, so a FIFO cannot hang here.
        os.close(os.open(root, os.O_RDONLY | os.O_NONBLOCK))
        with quiet_usd():
            # Each layer on its own first: a truncated or garbage sublayer is one error
            # naming it, where USD would skip it with a warning and compose the rest.
            # Held until the stage is composed, so USD reuses them instead of parsing twice.
            layers = [open_layer_file(root)]
            for sublayer in layers[0].subLayerPaths:
                sublayer_path = Path(sublayer) if os.path.isabs(sublayer) else root.parent / sublayer
                if sublayer_path.exists() or sublayer_path.is_symlink():
                    layers.append(open_layer_file(sublayer_path))
            try:
                return cls(root, only)
            except Tf.ErrorException as error:
                raise BadDataError(f"cannot open layer: {tf_message(error)}", where=where) from None

    @classmethod
    @contextlib.contextmanager
    def create(cls, folder: str | os.PathLike, settings: StageSettings, *, force: bool = False) -> Iterator["Asset"]:
        """Build a new asset in a staging folder and move it to ``folder`` on success.

        The asset name is the folder's name. An existing folder is replaced
        only with ``force``; it is swapped out only after the new asset is
        complete.
        """
        folder = named_path(folder)
        if settings.motion_format not in LAYER_FORMATS:
            raise UsageError(f"layer format must be one of {LAYER_FORMATS}, got {settings.motion_format!r}")
        with new_output(folder, force) as staging:
            root = cls._write_new(staging, folder.name, settings)
            asset = cls(root)
            yield asset
            asset.close()
            move_into_place(staging, folder)

    @classmethod
    @contextlib.contextmanager
    def derive(cls, source: str | os.PathLike, output: str | os.PathLike, *, force: bool = False,
               only: tuple[str, ...] | None = None) -> Iterator["Asset"]:
        """An open copy of the asset at ``source``, moved to the folder ``output`` when the block succeeds.

        The copy's root layer is renamed ``<output name>.usda``; its files are
        hard links where the file system allows (vrz replaces files, never
        edits them in place, so the source stays untouched). ``only`` is as for
        :meth:`open`.
        """
        source_root = cls.resolve_root(source)
        source_folder = source_root.parent.resolve()
        output = named_path(output)
        target = output.resolve()
        if target == source_folder or source_folder in target.parents:
            raise UsageError("the output must be a new folder outside the source asset", where=output)
        with new_output(output, force) as staging:
            copy = staging / output.name
            shutil.copytree(source_folder, copy, ignore=shutil.ignore_patterns(".*"), copy_function=_link_or_copy)
            root = copy / f"{output.name}.usda"
            if source_root.name != root.name:
                if root.exists():
                    raise UsageError(f"output name {output.name!r} clashes with a file of the asset", where=output)
                os.replace(copy / source_root.name, root)
            asset = cls.open(root, only=only)
            yield asset
            asset.close()
            move_into_place(copy, output)

    @staticmethod
    def _write_new(folder: Path, name: str, settings: StageSettings) -> Path:
        if settings.up_axis not in ("Y", "Z"):
            raise UsageError(f"up axis must be Y or Z, got {settings.up_axis!r}")
        prim_name = prim_name_for(name)
        sublayers = []
        for entity in _SUBLAYER_ORDER:
            extension = settings.motion_format if entity == "motion" else "usda"
            file_name = f"{entity}.{extension}"
            layer = Sdf.Layer.CreateAnonymous(f".{extension}")
            _set_layer_time_metadata(layer, settings.time_codes_per_second)
            layer.defaultPrim = prim_name
            export_layer(layer, folder / file_name)
            sublayers.append(f"./{file_name}")
        root = Sdf.Layer.CreateAnonymous(".usda")
        root.subLayerPaths = sublayers
        root.defaultPrim = prim_name
        key, field_name, value = ASSET_MARKER
        root.customLayerData = {key: {field_name: value}}
        _set_layer_time_metadata(root, settings.time_codes_per_second)
        root.pseudoRoot.SetInfo(UsdGeom.Tokens.upAxis, settings.up_axis)
        root.pseudoRoot.SetInfo(UsdGeom.Tokens.metersPerUnit, float(settings.meters_per_unit))
        Sdf.PrimSpec(root, prim_name, Sdf.SpecifierDef, "SkelRoot")
        root_path = folder / f"{name}.usda"
        export_layer(root, root_path)
        return root_path

    def _read_sublayers(self) -> dict[str, str]:
        files: dict[str, str] = {}
        for sublayer in self.stage.GetRootLayer().subLayerPaths:
            stem = Path(sublayer).stem
            if stem in ENTITIES:
                files[stem] = sublayer
        return files

    # -- layers ------------------------------------------------------------
    def layer_path(self, entity: str) -> Path:
        if entity not in ENTITIES:
            raise UsageError(f"unknown entity {entity!r}; entities are {ENTITIES}")
        if entity not in self._layer_files:
            raise BadDataError(f"asset has no {entity!r} layer", where=self.root_path)
        return (self.folder / self._layer_files[entity]).resolve()

    def layer(self, entity: str):
        path = self.layer_path(entity)
        layer = Sdf.Layer.Find(str(path)) or Sdf.Layer.FindOrOpen(str(path))
        if layer is None:
            raise BadDataError(f"cannot open the {entity!r} layer", where=path)
        return layer

    def all_layers(self) -> list:
        return list(self.stage.GetLayerStack(includeSessionLayers=True))

    def find_layer(self, identifier: str):
        return Sdf.Layer.Find(identifier)

    def own_files(self) -> frozenset[Path]:
        """Resolved paths of every file of the asset: its folder's files (textures, audio …) and its layers."""
        files = {self.folder.resolve()}
        for path in self.folder.rglob("*"):
            files.add(path.resolve())
        for layer in self.all_layers():
            if not layer.anonymous and layer.realPath:
                files.add(Path(layer.realPath).resolve())
        return frozenset(files)

    def entities(self) -> tuple[str, ...]:
        return tuple(entity for entity in ENTITIES if entity in self._layer_files)

    # -- steps -------------------------------------------------------------
    def view(self) -> View:
        return View(self.stage)

    def controller(self, entity: str) -> Controller:
        return Controller(self, entity)

    @property
    def default_prim(self):
        return self.stage.GetDefaultPrim()

    @property
    def time_codes_per_second(self) -> float:
        return float(self.stage.GetTimeCodesPerSecond())

    @property
    def up_axis(self) -> str:
        """The stage's up axis, ``"Y"`` or ``"Z"``."""
        return str(UsdGeom.GetStageUpAxis(self.stage))

    @property
    def meters_per_unit(self) -> float:
        """Metres per stage unit (``metersPerUnit``; vrz writes 1)."""
        return float(UsdGeom.GetStageMetersPerUnit(self.stage))

    def set_layer_format(self, entity: str, layer_format: str) -> None:
        """Store an entity layer as ``usda`` or ``usdc``: a new file, then the root's sublayer list.

        The root layer is the asset's manifest, so this is the asset's own
        edit, not a step's; the old file is removed after the root points at
        the new one.
        """
        if layer_format not in LAYER_FORMATS:
            raise UsageError(f"layer format must be one of {LAYER_FORMATS}, got {layer_format!r}")
        old_path = self.layer_path(entity)
        if old_path.suffix == f".{layer_format}":
            return
        new_path = old_path.with_suffix(f".{layer_format}")
        converted = Sdf.Layer.CreateAnonymous(f".{layer_format}")
        converted.TransferContent(self.layer(entity))
        export_layer(converted, new_path)
        root = self.stage.GetRootLayer()
        old_entry = self._layer_files[entity]
        new_entry = str(Path(old_entry).with_suffix(f".{layer_format}"))
        if not new_entry.startswith((".", "/")):
            new_entry = f"./{new_entry}"
        sublayers = list(root.subLayerPaths)
        sublayers[sublayers.index(old_entry)] = new_entry
        root.subLayerPaths = sublayers
        export_layer(root, self.root_path)
        self._layer_files[entity] = new_entry
        old_path.unlink(missing_ok=True)

    def update_time_range(self, start: float, end: float) -> None:
        """Author startTimeCode/endTimeCode on the root layer (the asset's own manifest)."""
        root = self.stage.GetRootLayer()
        root.startTimeCode = float(start)
        root.endTimeCode = float(end)
        export_layer(root, self.root_path)

    def close(self) -> None:
        self.stage = None
