"""Muscle meshes given as a GLB: one triangle mesh per muscle, found by node (or mesh) name.

The meshes are read in the file's scene space (node transforms applied):
metres, +Y up, at the skeleton's rest pose, the same space as the asset's
skel space at rest. :mod:`vrz_cli.bake_muscles` moves each into its muscle's
frame. A mesh used for a muscle must be closed (its volume is what the bake
preserves).
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from vrz_cli.core import quat
from vrz_cli.errors import BadDataError
from vrz_cli.io.gltf.read import accessor_array, read_gltf


@dataclass(frozen=True, eq=False)
class GivenMesh:
    """``points`` (P, 3) m in scene space, ``triangles`` (T, 3)."""

    name: str
    points: np.ndarray
    triangles: np.ndarray


def _local_matrix(node: dict) -> np.ndarray:
    if "matrix" in node:
        return np.asarray(node["matrix"], dtype=np.float64).reshape(4, 4).T
    matrix = np.eye(4)
    rotation = quat.to_matrix(quat.normalize(np.asarray(node.get("rotation", (0.0, 0.0, 0.0, 1.0)), dtype=np.float64)))
    matrix[:3, :3] = rotation * np.asarray(node.get("scale", (1.0, 1.0, 1.0)), dtype=np.float64)[None, :]
    matrix[:3, 3] = node.get("translation", (0.0, 0.0, 0.0))
    return matrix


def read_muscle_meshes(path: str | os.PathLike) -> dict[str, GivenMesh]:
    """Name → mesh of every node with a triangle mesh (its primitives joined), keyed by node and by mesh name."""
    document = read_gltf(path)
    json_doc = document.json
    nodes = json_doc.get("nodes", [])
    parents = {child: index for index, node in enumerate(nodes) for child in node.get("children", [])}
    world: dict[int, np.ndarray] = {}

    def world_matrix(index: int, depth: int = 0) -> np.ndarray:
        if index in world:
            return world[index]
        if depth > len(nodes):
            raise BadDataError("node hierarchy has a cycle", where=f"{path}#/nodes/{index}")
        local = _local_matrix(nodes[index])
        parent = parents.get(index)
        world[index] = local if parent is None else world_matrix(parent, depth + 1) @ local
        return world[index]

    meshes: dict[str, GivenMesh] = {}
    for index, node in enumerate(nodes):
        if "mesh" not in node:
            continue
        mesh = json_doc["meshes"][node["mesh"]]
        points_list, triangles_list, offset = [], [], 0
        for primitive in mesh.get("primitives", []):
            if primitive.get("mode", 4) != 4 or "POSITION" not in primitive.get("attributes", {}):
                continue
            points = np.asarray(accessor_array(document, primitive["attributes"]["POSITION"]), dtype=np.float64)
            if "indices" in primitive:
                indices = np.asarray(accessor_array(document, primitive["indices"]), dtype=np.int64).reshape(-1, 3)
            else:
                indices = np.arange(len(points), dtype=np.int64).reshape(-1, 3)
            points_list.append(points)
            triangles_list.append(indices + offset)
            offset += len(points)
        if not points_list:
            continue
        matrix = world_matrix(index)
        points = np.concatenate(points_list) @ matrix[:3, :3].T + matrix[:3, 3]
        triangles = np.concatenate(triangles_list)
        if np.linalg.det(matrix[:3, :3]) < 0:
            triangles = triangles[:, ::-1]
        for name in (node.get("name"), mesh.get("name")):
            if name and name not in meshes:
                meshes[str(name)] = GivenMesh(str(name), points, triangles)
    return meshes
