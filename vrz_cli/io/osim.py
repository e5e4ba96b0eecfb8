"""Reading OpenSim ``.osim`` models (XML, OpenSim 4 document versions 30000–49999 in the 4.x layout).

Our own reader on the stdlib expat parser (what ``xml.etree`` uses), bounded:
files over :data:`MAX_BYTES` are refused, a DOCTYPE or entity declaration is
refused (no entity expansion at all), nesting is capped at :data:`MAX_DEPTH`,
and numeric lists at :data:`MAX_VALUES` values.

What is read (:class:`OsimModel`):

* the BodySet (body names), the JointSet (CustomJoint with its
  SpatialTransform and the fixed-form joints of
  :data:`vrz_cli.core.osim_kinematics.JOINT_TYPES`, their offset frames and
  coordinates with ranges and defaults) as :class:`OsimKinematics`;
* every muscle of the ForceSet (any class whose name ends in ``Muscle`` or
  ``Muscle_Deprecated`` and that has a GeometryPath) with max_isometric_force,
  optimal_fiber_length, tendon_slack_length and pennation_angle_at_optimal;
  its PathPoint, ConditionalPathPoint and MovingPathPoint; its PathWrapSet;
* the wrap objects of the bodies (WrapCylinder, WrapEllipsoid, WrapSphere,
  WrapTorus).

Functions: Constant, LinearFunction, PolynomialFunction, SimmSpline,
NaturalCubicSpline (read as SimmSpline: same knots, same end conditions in
OpenSim), PiecewiseLinearFunction and MultiplierFunction. A function we do
not evaluate (e.g. GCVSpline) in a joint or a moving point is an error: the
kinematics would be wrong. Whole elements we skip (markers, constraints,
contact geometry, controllers, probes, non-muscle forces, unknown wrap
objects) are listed in :attr:`OsimModel.skipped` for one warning.

Muscle and wrap segments here are OpenSim **body names**; path point
locations are metres in the body frame (a point on an offset frame is moved
into its body's frame).
"""

from __future__ import annotations

import math
import os
import xml.parsers.expat
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from vrz_cli.core.muscle_path import ActionLineModel, MusclePathError, PathPoint, PathWrap, WrapObject
from vrz_cli.core.osim_functions import Function
from vrz_cli.core.osim_kinematics import (JOINT_TYPES, KinematicsError, OsimCoordinate, OsimFrame, OsimJoint,
                                          OsimKinematics, TransformAxis, frame_matrix, order_bodies, standard_axes)
from vrz_cli.errors import ParseError
from vrz_cli.io.inputs import read_regular_file

MAX_BYTES = 64 * 1024 * 1024
MAX_DEPTH = 64
MAX_VALUES = 100_000
SUPPORTED_VERSIONS = (30000, 49999)

WRAP_TAGS = {"WrapCylinder": "cylinder", "WrapEllipsoid": "ellipsoid", "WrapSphere": "sphere", "WrapTorus": "torus"}
POINT_TAGS = ("PathPoint", "ConditionalPathPoint", "MovingPathPoint")
FUNCTION_TAGS = ("Constant", "LinearFunction", "PolynomialFunction", "SimmSpline", "NaturalCubicSpline",
                 "PiecewiseLinearFunction", "MultiplierFunction")
# Model children that hold nothing a muscle or the kinematics needs.
_SKIPPED_SETS = ("MarkerSet", "ConstraintSet", "ContactGeometrySet", "ControllerSet", "ProbeSet", "ComponentSet")


@dataclass
class _Node:
    tag: str
    attrib: dict
    line: int
    children: list = field(default_factory=list)
    text: str = ""

    def find(self, tag: str) -> "_Node | None":
        for child in self.children:
            if child.tag == tag:
                return child
        return None

    def findtext(self, tag: str, default: str | None = None) -> str | None:
        child = self.find(tag)
        return default if child is None else child.text.strip()

    @property
    def name(self) -> str:
        return self.attrib.get("name", "")


@dataclass(frozen=True)
class OsimModel:
    """A parsed model. ``skipped``: descriptions of what was not read, e.g. ``"MarkerSet (3 Marker)"``."""

    name: str
    version: int
    kinematics: OsimKinematics
    muscles: tuple[ActionLineModel, ...]
    wrap_objects: tuple[WrapObject, ...]
    skipped: tuple[str, ...]
    path: Path | None = None
    body_masses: dict = field(default_factory=dict)


class _Reader:
    def __init__(self, where: str) -> None:
        self.where = where
        self.skipped: Counter = Counter()

    def error(self, message: str, node: _Node | None = None) -> ParseError:
        return ParseError(message, where=self.where, line=None if node is None else node.line)

    # -- values ------------------------------------------------------------
    def numbers(self, node: _Node, tag: str, count: int | None = None, default=None) -> tuple[float, ...]:
        child = node.find(tag)
        if child is None:
            if default is not None:
                return tuple(default)
            raise self.error(f"{node.tag} {node.name!r} has no <{tag}>", node)
        words = child.text.split()
        if len(words) > MAX_VALUES:
            raise self.error(f"<{tag}> has {len(words)} values (the limit is {MAX_VALUES})", child)
        try:
            values = tuple(float(word) for word in words)
        except ValueError:
            raise self.error(f"<{tag}> of {node.tag} {node.name!r} is not a list of numbers: {child.text.strip()[:40]!r}",
                             child) from None
        if not all(math.isfinite(v) for v in values):
            raise self.error(f"<{tag}> of {node.tag} {node.name!r} has a value that is not finite", child)
        if count is not None and len(values) != count:
            raise self.error(f"<{tag}> of {node.tag} {node.name!r} needs {count} numbers, got {len(values)}", child)
        return values

    def number(self, node: _Node, tag: str, default: float | None = None) -> float:
        if node.find(tag) is None and default is not None:
            return float(default)
        return self.numbers(node, tag, 1)[0]

    def flag(self, node: _Node, tag: str, default: bool) -> bool:
        text = node.findtext(tag)
        return default if not text else text.lower() in ("true", "1")

    def function(self, node: _Node, owner: str) -> Function:
        tag = node.tag
        try:
            if tag == "Constant":
                return Function("constant", value=self.number(node, "value"))
            if tag == "LinearFunction":
                return Function("linear", coefficients=self.numbers(node, "coefficients", 2))
            if tag == "PolynomialFunction":
                return Function("polynomial", coefficients=self.numbers(node, "coefficients"))
            if tag in ("SimmSpline", "NaturalCubicSpline"):
                return Function("spline", x=self.numbers(node, "x"), y=self.numbers(node, "y"))
            if tag == "PiecewiseLinearFunction":
                return Function("piecewise_linear", x=self.numbers(node, "x"), y=self.numbers(node, "y"))
            if tag == "MultiplierFunction":
                inner = self.function_child(node.find("function") or node, owner)
                return Function("multiplier", scale=self.number(node, "scale", 1.0), inner=inner)
        except ValueError as error:
            raise self.error(f"{owner}: {tag}: {error}", node) from None
        raise self.error(f"{owner}: unsupported function {tag!r} (supported: {', '.join(FUNCTION_TAGS)})", node)

    def function_child(self, node: _Node, owner: str) -> Function:
        for child in node.children:
            if child.tag in FUNCTION_TAGS or child.tag.endswith(("Function", "Spline", "Constant")):
                return self.function(child, owner)
        raise self.error(f"{owner}: no function in <{node.tag}>", node)

    # -- frames ------------------------------------------------------------
    def offset_frame(self, node: _Node, bodies: set[str], ground: str) -> OsimFrame:
        body = _last(node.findtext("socket_parent", "") or "")
        if body not in bodies and body != ground:
            raise self.error(f"frame {node.name!r} is attached to {body!r}, which is not a body", node)
        return OsimFrame(body, self.numbers(node, "translation", 3, (0, 0, 0)),
                         self.numbers(node, "orientation", 3, (0, 0, 0)))


def _last(path: str) -> str:
    return path.strip().rstrip("/").split("/")[-1]


def _parse_xml(data: bytes, where: str) -> _Node:
    parser = xml.parsers.expat.ParserCreate()
    root: list[_Node] = []
    stack: list[_Node] = []

    def start(tag, attrib):
        node = _Node(tag, attrib, parser.CurrentLineNumber)
        if stack:
            stack[-1].children.append(node)
        else:
            root.append(node)
        stack.append(node)
        if len(stack) > MAX_DEPTH:
            raise ParseError(f"XML nested deeper than {MAX_DEPTH} elements", where=where, line=node.line)

    def end(tag):
        node = stack.pop()
        node.text = "".join(node.text)

    def text(data):
        node = stack[-1]
        if isinstance(node.text, str):
            node.text = [node.text]
        node.text.append(data)
        if len(node.text) > MAX_VALUES:
            raise ParseError(f"text of <{node.tag}> is too long", where=where, line=node.line)

    def refuse(*_args):
        raise ParseError("DOCTYPE and entity declarations are not allowed in a .osim file", where=where,
                         line=parser.CurrentLineNumber)

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = text
    parser.StartDoctypeDeclHandler = refuse
    parser.EntityDeclHandler = refuse
    try:
        parser.Parse(data, True)
    except xml.parsers.expat.ExpatError as error:
        raise ParseError(f"not an XML file: {xml.parsers.expat.ErrorString(error.code)}", where=where,
                         line=error.lineno) from None
    if not root:
        raise ParseError("not an XML file: no root element", where=where)
    return root[0]


def read_osim(path: str | os.PathLike) -> OsimModel:
    """Parse the ``.osim`` file at ``path``; :class:`ParseError` (exit 1) with file and line for bad input."""
    path = Path(path)
    where = os.fspath(path)
    # regular files only (a FIFO or device is refused, not read), at most MAX_BYTES
    data = read_regular_file(path, what=".osim file", max_bytes=MAX_BYTES, error=ParseError)
    model = parse_osim(data, where)
    return OsimModel(**{**model.__dict__, "path": path})


def parse_osim(data: bytes, where: str = "<osim>") -> OsimModel:
    """Parse ``.osim`` XML bytes (see the module docstring)."""
    document = _parse_xml(data, where)
    reader = _Reader(where)
    if document.tag != "OpenSimDocument":
        raise reader.error(f"not an OpenSim model: the root element is <{document.tag}>, not <OpenSimDocument>", document)
    version_text = document.attrib.get("Version", "")
    try:
        version = int(version_text)
    except ValueError:
        raise reader.error(f"OpenSimDocument Version {version_text!r} is not a number", document) from None
    if not SUPPORTED_VERSIONS[0] <= version <= SUPPORTED_VERSIONS[1]:
        raise reader.error(f"unsupported OpenSim document version {version} "
                           f"(supported: {SUPPORTED_VERSIONS[0]}–{SUPPORTED_VERSIONS[1]}, OpenSim 4 models)", document)
    model_node = document.find("Model")
    if model_node is None:
        raise reader.error("OpenSimDocument has no <Model>", document)
    if model_node.find("JointSet") is None:
        raise reader.error("the model has no <JointSet> (OpenSim 3 layout with joints inside bodies is not "
                           "supported; re-save the model with OpenSim 4)", model_node)
    for child in model_node.children:
        if child.tag in _SKIPPED_SETS:
            objects = child.find("objects")
            items = Counter(item.tag for item in (objects.children if objects is not None else []))
            if items:
                reader.skipped[f"{child.tag} ({', '.join(f'{n} {t}' for t, n in sorted(items.items()))})"] += 1
    ground_node = model_node.find("Ground")
    ground = ground_node.name if ground_node is not None and ground_node.name else "ground"
    body_nodes = _objects(model_node.find("BodySet"))
    bodies = {node.name for node in body_nodes if node.tag == "Body"}
    for node in body_nodes:
        if node.tag != "Body":
            reader.skipped[f"{node.tag} {node.name!r}"] += 1
    frames = _frames(reader, model_node, body_nodes, ground_node, bodies, ground)
    kinematics = _kinematics(reader, model_node, bodies, ground, frames)
    wraps = _wrap_objects(reader, body_nodes + ([ground_node] if ground_node is not None else []))
    muscles = _muscles(reader, model_node, frames, {w.name for w in wraps}, set(kinematics.coordinate_names))
    masses = {node.name: float(node.findtext("mass", "0") or 0) for node in body_nodes if node.tag == "Body"}
    skipped = tuple(f"{text}" if n == 1 else f"{text} ×{n}" for text, n in reader.skipped.items())
    return OsimModel(model_node.name, version, kinematics, muscles, wraps, skipped, body_masses=masses)


def _objects(node: _Node | None) -> list[_Node]:
    if node is None:
        return []
    objects = node.find("objects")
    return [] if objects is None else list(objects.children)


def _frames(reader, model_node, body_nodes, ground_node, bodies, ground) -> dict[str, tuple[str, np.ndarray]]:
    """Frame paths -> (body, 4×4 transform in the body), for the bodies, ground, joint and body offset frames."""
    frames = {ground: (ground, np.eye(4)), f"/{ground}": (ground, np.eye(4))}
    for body in bodies:
        frames[f"/bodyset/{body}"] = (body, np.eye(4))
        frames[body] = (body, np.eye(4))
    for node in body_nodes:
        components = node.find("components")
        for child in components.children if components is not None else []:
            if child.tag == "PhysicalOffsetFrame":
                frame = reader.offset_frame(child, bodies, ground)
                frames[f"/bodyset/{node.name}/{child.name}"] = (frame.body, frame_matrix(frame))
    for joint in _objects(model_node.find("JointSet")):
        offsets = joint.find("frames")
        for child in offsets.children if offsets is not None else []:
            if child.tag == "PhysicalOffsetFrame":
                frame = reader.offset_frame(child, bodies, ground)
                frames[f"/jointset/{joint.name}/{child.name}"] = (frame.body, frame_matrix(frame))
    return frames


def _resolve_frame(reader, frames, socket: str, node: _Node, owner: str) -> tuple[str, np.ndarray]:
    socket = socket.strip()
    if socket in frames:
        return frames[socket]
    name = _last(socket)
    if name in frames:
        return frames[name]
    raise reader.error(f"{owner} is attached to {name or socket!r}, which is not a body of the model", node)


def _kinematics(reader, model_node, bodies, ground, frames) -> OsimKinematics:
    joints: list[OsimJoint] = []
    coordinates: list[OsimCoordinate] = []
    for node in _objects(model_node.find("JointSet")):
        if node.tag not in JOINT_TYPES:
            raise reader.error(f"joint {node.name!r}: unsupported joint type {node.tag!r} "
                               f"(supported: {', '.join(JOINT_TYPES)})", node)
        local = {}
        offsets = node.find("frames")
        for child in offsets.children if offsets is not None else []:
            if child.tag == "PhysicalOffsetFrame":
                local[child.name] = reader.offset_frame(child, bodies, ground)

        def frame_of(socket_tag: str) -> OsimFrame:
            socket = node.findtext(socket_tag, "") or ""
            name = _last(socket)
            if name in local:
                return local[name]
            if name in bodies or name == ground:
                return OsimFrame(name)
            raise reader.error(f"joint {node.name!r}: {socket_tag} {socket!r} is not a frame or body of the model", node)

        parent, child = frame_of("socket_parent_frame"), frame_of("socket_child_frame")
        names = []
        coordinate_nodes = node.find("coordinates")
        for coordinate in coordinate_nodes.children if coordinate_nodes is not None else []:
            if coordinate.tag != "Coordinate":
                continue
            low, high = reader.numbers(coordinate, "range", 2, (-math.pi, math.pi))
            coordinates.append(OsimCoordinate(
                coordinate.name, node.name, "rotational", (low, high), reader.number(coordinate, "default_value", 0.0),
                reader.flag(coordinate, "locked", False), reader.flag(coordinate, "clamped", False)))
            names.append(coordinate.name)
        if node.tag == "CustomJoint":
            axes = _spatial_transform(reader, node, set(names))
        else:
            try:
                axes = standard_axes(node.tag, tuple(names))
            except KinematicsError as error:
                raise reader.error(f"joint {node.name!r}: {error}", node) from None
        for axis in axes:
            if axis.kind == "translation" and axis.coordinate:
                # translational if it drives a translation only (OpenSim's motion type)
                if not any(a.coordinate == axis.coordinate and a.kind == "rotation" for a in axes):
                    index = next(i for i, c in enumerate(coordinates) if c.name == axis.coordinate)
                    coordinates[index] = OsimCoordinate(**{**coordinates[index].__dict__, "kind": "translational",
                                                           "range": coordinates[index].range})
        joints.append(OsimJoint(node.name, node.tag, parent, child, axes, tuple(names)))
    if not joints:
        raise reader.error("the model has no joints", model_node)
    try:
        ordered_bodies, ordered_joints = order_bodies(ground, joints)
    except KinematicsError as error:
        raise reader.error(str(error), model_node) from None
    unconnected = sorted(bodies - set(ordered_bodies))
    if unconnected:
        raise reader.error(f"bodies {', '.join(map(repr, unconnected))} have no joint", model_node)
    return OsimKinematics(ground, ordered_bodies, ordered_joints, tuple(coordinates))


def _spatial_transform(reader, node: _Node, coordinate_names: set[str]) -> tuple[TransformAxis, ...]:
    transform = node.find("SpatialTransform")
    if transform is None:
        raise reader.error(f"CustomJoint {node.name!r} has no <SpatialTransform>", node)
    axes = []
    for axis_node in transform.children:
        if axis_node.tag != "TransformAxis":
            continue
        owner = f"joint {node.name!r} {axis_node.name}"
        kind = "rotation" if axis_node.name.startswith("rotation") else "translation"
        driving = (axis_node.findtext("coordinates", "") or "").split()
        if len(driving) > 1:
            raise reader.error(f"{owner}: a transform axis driven by {len(driving)} coordinates is not supported",
                               axis_node)
        if driving and driving[0] not in coordinate_names:
            raise reader.error(f"{owner}: coordinate {driving[0]!r} is not a coordinate of the joint", axis_node)
        direction = reader.numbers(axis_node, "axis", 3)
        if not any(direction):
            raise reader.error(f"{owner}: the axis is zero", axis_node)
        function_node = next((c for c in axis_node.children if c.tag not in ("coordinates", "axis")), None)
        if function_node is None:
            function = Function("linear", coefficients=(1.0, 0.0)) if driving else Function("constant")
        elif function_node.tag == "function":
            function = reader.function_child(function_node, owner)
        else:
            function = reader.function(function_node, owner)
        axes.append(TransformAxis(kind, direction, driving[0] if driving else "", function))
    rotations = [a for a in axes if a.kind == "rotation"]
    return tuple(rotations + [a for a in axes if a.kind == "translation"])


def _wrap_objects(reader, body_nodes) -> tuple[WrapObject, ...]:
    wraps = []
    for body in body_nodes:
        for node in _objects(body.find("WrapObjectSet")):
            kind = WRAP_TAGS.get(node.tag)
            if kind is None:
                reader.skipped[f"wrap object {node.tag} {node.name!r}"] += 1
                continue
            quadrant = (node.findtext("quadrant", "all") or "all").strip().lower()
            quadrant = f"+{quadrant}" if quadrant in ("x", "y", "z") else quadrant
            try:
                wraps.append(WrapObject(
                    node.name, body.name, kind,
                    translation=reader.numbers(node, "translation", 3, (0, 0, 0)),
                    rotation=reader.numbers(node, "xyz_body_rotation", 3, (0, 0, 0)),
                    radius=reader.number(node, "radius", 0.0),
                    length=reader.number(node, "length", 0.0),
                    dimensions=reader.numbers(node, "dimensions", 3, (0, 0, 0)),
                    inner_radius=reader.number(node, "inner_radius", 0.0),
                    outer_radius=reader.number(node, "outer_radius", 0.0),
                    quadrant=quadrant, active=reader.flag(node, "active", True)))
            except MusclePathError as error:
                raise reader.error(str(error), node) from None
    return tuple(wraps)


def _muscles(reader, model_node, frames, wrap_names: set[str], coordinate_names: set[str]) -> tuple[ActionLineModel, ...]:
    muscles = []
    for node in _objects(model_node.find("ForceSet")):
        path_node = node.find("GeometryPath")
        if path_node is None or not node.tag.endswith(("Muscle", "Muscle_Deprecated")):
            reader.skipped[f"force {node.tag} {node.name!r}"] += 1
            continue
        owner = f"muscle {node.name!r}"
        points = []
        for point_node in _objects(path_node.find("PathPointSet")):
            if point_node.tag not in POINT_TAGS:
                raise reader.error(f"{owner}: unsupported path point {point_node.tag!r} {point_node.name!r} "
                                   f"(supported: {', '.join(POINT_TAGS)})", point_node)
            points.append(_path_point(reader, point_node, frames, owner, coordinate_names))
        wraps = []
        for wrap_node in _objects(path_node.find("PathWrapSet")):
            target = wrap_node.findtext("wrap_object", "") or ""
            if target not in wrap_names:
                reader.skipped[f"{owner}: wrap over {target!r} (not a supported wrap object)"] += 1
                continue
            low, high = reader.numbers(wrap_node, "range", 2, (-1, -1))
            wraps.append(PathWrap(target, (wrap_node.findtext("method", "hybrid") or "hybrid"), (int(low), int(high))))
        try:
            muscles.append(ActionLineModel(
                node.name, tuple(points),
                max_isometric_force=reader.number(node, "max_isometric_force", 0.0),
                optimal_fiber_length=reader.number(node, "optimal_fiber_length", 0.0),
                tendon_slack_length=reader.number(node, "tendon_slack_length", 0.0),
                pennation_angle=reader.number(node, "pennation_angle_at_optimal", 0.0),
                wraps=tuple(wraps), muscle_type=node.tag))
        except MusclePathError as error:
            raise reader.error(str(error), node) from None
    return tuple(muscles)


def _path_point(reader, node: _Node, frames, owner: str, coordinate_names: set[str]) -> PathPoint:
    socket = node.findtext("socket_parent_frame", "") or node.findtext("body", "") or ""
    body, transform = _resolve_frame(reader, frames, socket, node, f"{owner}: path point {node.name!r}")
    location = np.asarray(reader.numbers(node, "location", 3, (0, 0, 0)))
    location = tuple(float(v) for v in transform[:3, :3] @ location + transform[:3, 3])

    def coordinate_of(tag: str) -> str:
        name = _last(node.findtext(tag, "") or "")
        if name not in coordinate_names:
            raise reader.error(f"{owner}: path point {node.name!r}: {tag} names {name!r}, "
                               f"which is not a coordinate of the model", node)
        return name

    try:
        if node.tag == "ConditionalPathPoint":
            low, high = reader.numbers(node, "range", 2)
            return PathPoint(node.name, body, location, "conditional", coordinate=coordinate_of("socket_coordinate"),
                             active_range=(low, high))
        if node.tag == "MovingPathPoint":
            if not np.allclose(transform, np.eye(4)):
                raise reader.error(f"{owner}: moving path point {node.name!r} on an offset frame is not supported", node)
            functions, names = [], []
            for axis in "xyz":
                holder = node.find(f"{axis}_location")
                if holder is None:
                    raise reader.error(f"{owner}: moving path point {node.name!r} has no <{axis}_location>", node)
                functions.append(reader.function_child(holder, f"{owner}: {node.name}"))
                names.append(coordinate_of(f"socket_{axis}_coordinate"))
            return PathPoint(node.name, body, location, "moving", moving_coordinates=tuple(names),
                             moving_functions=tuple(functions))
        return PathPoint(node.name, body, location)
    except MusclePathError as error:
        raise reader.error(str(error), node) from None


MAX_MOTION_ROWS = 200_000  # 33 minutes at 100 Hz; the clip's transforms stay within ~300 MB


def read_motion(path: str | os.PathLike, kinematics: OsimKinematics) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Times (F,) seconds and coordinate values (name -> (F,), radians/metres) of an OpenSim ``.mot``/``.sto`` file.

    Columns are coordinate names or OpenSim 4 paths (``/jointset/knee_r/knee_angle_r/value``);
    other columns (speeds, forces) are ignored, coordinates without a column keep their defaults.
    ``inDegrees=yes`` converts rotational coordinates to radians.
    """
    where = os.fspath(path)
    data = read_regular_file(path, what="motion file", max_bytes=MAX_BYTES, error=ParseError)
    try:
        lines = data.decode("utf-8").splitlines()
    except UnicodeDecodeError:
        raise ParseError("not a text file", where=where) from None
    in_degrees = False
    header_end = next((i for i, line in enumerate(lines) if line.strip().lower() == "endheader"), None)
    if header_end is None:
        raise ParseError("not an OpenSim motion file (no 'endheader' line)", where=where)
    for line in lines[:header_end]:
        if line.strip().lower().replace(" ", "") == "indegrees=yes":
            in_degrees = True
    if header_end + 1 >= len(lines):
        raise ParseError("no column labels after 'endheader'", where=where, line=header_end + 1)
    labels = lines[header_end + 1].split("\t") if "\t" in lines[header_end + 1] else lines[header_end + 1].split()
    labels = [label.strip() for label in labels]
    if not labels or labels[0].lower() != "time":
        raise ParseError(f"the first column must be 'time', got {labels[0] if labels else ''!r}", where=where,
                         line=header_end + 2)
    rows = []
    for number, line in enumerate(lines[header_end + 2:], start=header_end + 3):
        if not line.strip():
            continue
        if len(rows) >= MAX_MOTION_ROWS:
            raise ParseError(f"more than {MAX_MOTION_ROWS} rows", where=where, line=number)
        words = line.split()
        if len(words) != len(labels):
            raise ParseError(f"row has {len(words)} values for {len(labels)} columns", where=where, line=number)
        try:
            row = [float(word) for word in words]
        except ValueError:
            raise ParseError("row has a value that is not a number", where=where, line=number) from None
        if not all(math.isfinite(v) for v in row):
            raise ParseError("row has a value that is not finite", where=where, line=number)
        rows.append(row)
    if not rows:
        raise ParseError("the motion file has no rows", where=where)
    table = np.array(rows)
    kinds = {c.name: c.kind for c in kinematics.coordinates}
    values = {}
    for column, label in enumerate(labels[1:], start=1):
        parts = [p for p in label.split("/") if p]
        name = parts[-2] if len(parts) >= 2 and parts[-1] == "value" else (parts[-1] if parts else "")
        if name in kinds and name not in values:
            column_values = table[:, column]
            if in_degrees and kinds[name] == "rotational":
                column_values = np.radians(column_values)
            values[name] = column_values
    if not values:
        raise ParseError("no column names a coordinate of the model", where=where, line=header_end + 2)
    return table[:, 0], values
