"""Tracked clips in the motion layer: the SkelAnimation plus the per-sensor states as time samples.

On a tracked SkelAnimation under ``/<root>/Motion``:

* ``uniform string[] vrz:tracking:sensors``: the sensor ids, in map order;
* ``token[] vrz:tracking:states``: per time code, one of ``valid``,
  ``unstable``, ``invalid`` per sensor (in the order of the ids). Authored at
  time code 0 and wherever a state changes; tokens hold between samples;
* customData ``vrz:tracking``: the method's parameters and the joints that
  were tracked, filled and held; ``vrz:source`` (the stream file),
  ``vrz:framesPerSecond``, ``vrz:frameCount`` as for imported clips.
"""

from __future__ import annotations

import numpy as np
from pxr import Sdf, UsdGeom, Vt

from vrz_cli.usd.skel import MOTION_SCOPE, bind_animation, write_animation
from vrz_cli.usd.stage import Asset

__all__ = ["write_tracked_clip", "read_sensor_states"]

SENSORS_ATTRIBUTE = "vrz:tracking:sensors"
STATES_ATTRIBUTE = "vrz:tracking:states"


def write_tracked_clip(asset: Asset, skel_path, joint_paths, name: str, translations: np.ndarray, rotations: np.ndarray,
                       sensor_ids, states: np.ndarray, state_names, *, frames_per_second: float, source_name: str,
                       metadata: dict) -> str:
    """Write clip ``name`` ((F, J, 3) translations, (F, J, 4) x y z w rotations) and bind it; ``states`` (F, S) codes."""
    root = asset.default_prim.GetPath()
    path = root.AppendChild(MOTION_SCOPE).AppendChild(name)
    with asset.controller("motion") as controller:
        stage = controller.stage
        UsdGeom.Scope.Define(stage, root.AppendChild(MOTION_SCOPE))
        animation = write_animation(stage, path, list(joint_paths), translations, rotations)
        prim = animation.GetPrim()
        prim.SetCustomDataByKey("vrz:source", source_name)
        prim.SetCustomDataByKey("vrz:framesPerSecond", float(frames_per_second))
        prim.SetCustomDataByKey("vrz:frameCount", int(rotations.shape[0]))
        prim.SetCustomDataByKey("vrz:tracking", metadata)
        prim.CreateAttribute(SENSORS_ATTRIBUTE, Sdf.ValueTypeNames.StringArray, custom=True,
                             variability=Sdf.VariabilityUniform).Set(Vt.StringArray(list(sensor_ids)))
        attribute = prim.CreateAttribute(STATES_ATTRIBUTE, Sdf.ValueTypeNames.TokenArray, custom=True)
        layer = controller.layer
        spec_path = stage.GetEditTarget().MapToSpecPath(attribute.GetPath())
        names = list(state_names)
        changed = np.concatenate(([True], np.any(states[1:] != states[:-1], axis=1))) if len(states) else []
        with Sdf.ChangeBlock():
            for frame in np.flatnonzero(changed):
                layer.SetTimeSample(spec_path, float(frame), Vt.TokenArray([names[code] for code in states[frame]]))
        bind_animation(stage, Sdf.Path(str(skel_path)), path)
    return str(path)


def read_sensor_states(animation_prim) -> tuple[list[str], list[tuple[float, list[str]]]]:
    """The sensor ids and the (time code, states) samples of a tracked clip."""
    sensors = animation_prim.GetAttribute(SENSORS_ATTRIBUTE)
    states = animation_prim.GetAttribute(STATES_ATTRIBUTE)
    ids = list(sensors.Get() or []) if sensors else []
    samples = [(time, list(states.Get(time))) for time in states.GetTimeSamples()] if states else []
    return ids, samples
