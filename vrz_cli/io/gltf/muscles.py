"""Baked muscle meshes as glTF nodes with TRS animation (three.js and Blender play the bulging as node scale).

Each muscle is one node holding one triangle mesh (its points in the muscle
frame) and its own translation, rotation (x y z w) and scale; the bake's
samples become LINEAR channels of the animation of the baked clip. Values
arrive in stage units and are scaled to metres here; scale is unitless.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from vrz_cli.io.gltf.write import ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER, GltfBuilder


def add_muscle_nodes(builder: GltfBuilder, baked: Sequence, meters_per_unit: float) -> list[tuple[int, object]]:
    """A mesh, a material and a node (posed at the first sample) per baked muscle; returns ``(node, baked)`` pairs."""
    nodes = []
    materials: dict[tuple, int] = {}
    for muscle in baked:
        points = np.asarray(muscle.points, dtype=np.float64) * meters_per_unit
        attributes = {"POSITION": builder.add_accessor(points.astype(np.float32), target=ARRAY_BUFFER)}
        if muscle.normals is not None:
            normals = np.asarray(muscle.normals, dtype=np.float64)
            normals = normals / np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-12)
            attributes["NORMAL"] = builder.add_accessor(normals.astype(np.float32), target=ARRAY_BUFFER)
        index_dtype = np.uint16 if len(points) < 65535 else np.uint32
        color = tuple(round(float(c), 4) for c in muscle.color)
        if color not in materials:
            materials[color] = builder.add_material(f"Muscle_{len(materials)}", base_color_factor=[*color, 1.0],
                                                    metallic_factor=0.0, roughness_factor=0.6)
        mesh = builder.add_mesh([{
            "attributes": attributes,
            "indices": builder.add_accessor(np.asarray(muscle.triangles).reshape(-1).astype(index_dtype),
                                            target=ELEMENT_ARRAY_BUFFER),
            "material": materials[color],
            "mode": 4,
        }], name=muscle.name)
        node = builder.add_node(
            name=muscle.name, mesh=mesh,
            translation=(np.asarray(muscle.translations[0]) * meters_per_unit).tolist(),
            rotation=_unit(muscle.orientations[0]).tolist(),
            scale=np.asarray(muscle.scales[0], dtype=np.float64).tolist(),
            extras={"vrz": {"muscle": muscle.name}})
        nodes.append((node, muscle))
    return nodes


def _unit(q) -> np.ndarray:
    q = np.asarray(q, dtype=np.float64)
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def muscle_channels(builder: GltfBuilder, muscle_nodes, clip: str, first_time_code: float, time_codes_per_second: float,
                    meters_per_unit: float) -> list:
    """Translation, rotation and scale channels of the muscles baked for ``clip``; times in seconds from its first sample."""
    channels = []
    for node, muscle in muscle_nodes:
        if muscle.clip is not None and muscle.clip != clip:
            continue
        times = (np.asarray(muscle.times, dtype=np.float64) - first_time_code) / time_codes_per_second
        keep = times >= 0.0
        if not np.any(keep):
            continue
        channels.append(builder.add_sampler_channel(times[keep], np.asarray(muscle.translations)[keep] * meters_per_unit,
                                                    node, "translation"))
        channels.append(builder.add_sampler_channel(times[keep], _unit(np.asarray(muscle.orientations)[keep]), node, "rotation"))
        channels.append(builder.add_sampler_channel(times[keep], np.asarray(muscle.scales)[keep], node, "scale"))
    return channels
