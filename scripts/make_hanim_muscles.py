"""Write samples/muscles/hanim_loa2.toml: gait2392 and arm26 muscles attached to the H-Anim LOA-2 reference.

Run from the repository root with the ``opensim`` wheel installed::

    python3 scripts/make_hanim_muscles.py [../shared/data/opensim] > samples/muscles/hanim_loa2.toml

OpenSim puts each path point in ground at the model's default pose (moving
points where their functions put them, conditional points only if active
there). Each OpenSim body is mapped onto the H-Anim segment it corresponds
to; a point's position relative to the body's joint centre is turned into
H-Anim axes (OpenSim x forward, y up, z right → H-Anim +Z forward, +Y up,
+X left), rotated so the segment's long axis (joint → child joint) matches
the reference's and scaled by the ratio of the two segment lengths. The
right side's muscles are mirrored across X = 0 for the left side.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from vrz_cli import hanim
from vrz_cli.core import quat

LEG = ("glut_max2", "glut_med2", "add_long", "add_mag2", "semimem", "semiten", "bifemlh", "bifemsh", "sar", "tfl",
       "grac", "iliacus", "psoas", "rect_fem", "vas_med", "vas_lat", "med_gas", "lat_gas", "soleus", "tib_ant")
ARM = ("BIClong", "BICshort", "BRA", "TRIlong", "TRIlat", "TRImed")
FAN = {"glut_max2", "glut_med2", "add_mag2"}
WIDTH_HEIGHT = {"soleus": 1.8, "vas_lat": 1.3, "vas_med": 1.3, "sar": 1.5, "grac": 1.4, "tfl": 1.4, "BRA": 1.3}
# OpenSim (x forward, y up, z right) to H-Anim (x left, y up, z forward).
AXES = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])


def _vector(vec3) -> np.ndarray:
    return np.array([vec3.get(0), vec3.get(1), vec3.get(2)])


def _model(path: Path):
    import opensim

    # OpenSim logs to stdout, which is where the file goes.
    opensim.Logger.setLevelString("off")
    model = opensim.Model(str(path))
    state = model.initSystem()
    return model, state


def main(folder: Path) -> str:
    reference = hanim.reference_skeleton(2)
    at = dict(zip(reference.joint_names, reference.rest_positions))
    lines = [
        "# Muscles of the H-Anim LOA-2 reference humanoid (vrz hanim skeleton --loa 2), for vrz bake-muscles --muscles.",
        "# Taken from OpenSim's gait2392 (legs) and arm26 (arms) by segment: each point's position relative to its",
        "# body's joint centre at the default pose, turned into H-Anim axes and scaled to the reference's segment",
        "# lengths; the right side mirrored for the left. Written by scripts/make_hanim_muscles.py. Forces N, lengths m.",
        "# Modified from the OpenSim models gait2392 (Delp S.L., Loan J.P., Hoy M.G., Zajac F.E., Topp E.L., Rosen J.M.,",
        "# Thelen D.G., Anderson F.C., Seth A.) and arm26 (The OpenSim Development Team, after Kate Holzbaur), both",
        "# CC BY 3.0, http://creativecommons.org/licenses/by/3.0/ (see SOURCES.md).",
        'format = "vrz-muscles"',
        "version = 1",
        'axes = "skeleton"',
        "",
        "[defaults]",
        "twist_weight = 0.5",
        "",
    ]
    muscles = []

    def segment_map(anchor_g, child_g, anchor_h, child_h):
        source = AXES @ (child_g - anchor_g)
        target = child_h - anchor_h
        rotation = quat.between_vectors(source, target)
        scale = np.linalg.norm(target) / np.linalg.norm(source)
        return lambda p: anchor_h + scale * quat.rotate(rotation, AXES @ (p - anchor_g))

    # gait2392: the right leg.
    model, state = _model(folder / "gait2392_thelen2003muscle.osim")
    body = {name: _vector(model.getBodySet().get(name).getPositionInGround(state))
            for name in ("pelvis", "femur_r", "femur_l", "tibia_r", "talus_r", "toes_r")}
    hips_g = 0.5 * (body["femur_r"] + body["femur_l"])
    hips_h = 0.5 * (at["r_hip"] + at["l_hip"])
    pelvis_scale = np.linalg.norm(at["r_hip"] - at["l_hip"]) / np.linalg.norm(body["femur_r"] - body["femur_l"])
    thigh = segment_map(body["femur_r"], body["tibia_r"], at["r_hip"], at["r_knee"])
    calf = segment_map(body["tibia_r"], body["talus_r"], at["r_knee"], at["r_talocrural"])
    foot = segment_map(body["talus_r"], body["toes_r"], at["r_talocrural"], at["r_metatarsophalangeal"])
    leg_segments = {
        "pelvis": ("pelvis", "sacroiliac", lambda p: hips_h + pelvis_scale * (AXES @ (p - hips_g))),
        "femur_r": ("r_thigh", "r_hip", thigh),
        "tibia_r": ("r_calf", "r_knee", calf),
        "talus_r": ("r_talus", "r_talocrural", foot),
        "calcn_r": ("r_talus", "r_talocrural", foot),
        "toes_r": ("r_tarsal_proximal_phalanx", "r_metatarsophalangeal", foot),
    }
    for name in LEG:
        muscles.append(_muscle(model, state, f"{name}_r", name, leg_segments, at, "gait2392"))

    # arm26: the right arm; its base body carries the shoulder girdle.
    model, state = _model(folder / "arm26.osim")
    shoulder_g = _vector(model.getBodySet().get("r_humerus").getPositionInGround(state))
    elbow_g = _vector(model.getBodySet().get("r_ulna_radius_hand").getPositionInGround(state))
    upper = segment_map(shoulder_g, elbow_g, at["r_shoulder"], at["r_elbow"])
    arm_segments = {
        "base": ("r_scapula", "r_acromioclavicular", upper),
        "r_humerus": ("r_upperarm", "r_shoulder", upper),
        "r_ulna_radius_hand": ("r_forearm", "r_elbow", upper),
    }
    for name in ARM:
        muscles.append(_muscle(model, state, name, name, arm_segments, at, "arm26"))

    for side in ("r", "l"):
        for muscle in muscles:
            lines += _entry(muscle, side)
    return "\n".join(lines) + "\n"


def _muscle(model, state, osim_name, short, segments, at, source):
    muscle = model.getMuscles().get(osim_name)
    point_set = muscle.getGeometryPath().getPathPointSet()
    points = []
    for index in range(point_set.getSize()):
        point = point_set.get(index)
        if not point.isActive(state):
            continue
        body = point.getParentFrame().getName()
        segment, joint, mapping = segments[body]
        world = mapping(_vector(point.getLocationInGround(state)))
        points.append((segment, world - at[joint]))
    return {
        "short": short,
        "source": f"{source} {osim_name}",
        "force": muscle.getMaxIsometricForce(),
        "fibre": muscle.getOptimalFiberLength(),
        "tendon": muscle.getTendonSlackLength(),
        "pennation": muscle.getPennationAngleAtOptimalFiberLength(),
        "points": points,
    }


def _entry(muscle, side):
    mirror = np.array([1.0, 1.0, 1.0]) if side == "r" else np.array([-1.0, 1.0, 1.0])
    lines = [
        "[[muscle]]",
        f'name = "{side}_{muscle["short"]}"',
        f'source = "{muscle["source"]}"',
        f'shape = "{"fan" if muscle["short"] in FAN else "fusiform"}"',
        f"max_isometric_force = {muscle['force']:.1f}",
        f"optimal_fiber_length = {muscle['fibre']:.4f}",
        f"tendon_slack_length = {muscle['tendon']:.4f}",
        f"pennation_angle = {muscle['pennation']:.4f}",
    ]
    if muscle["short"] in WIDTH_HEIGHT:
        lines.append(f"width_height_ratio = {WIDTH_HEIGHT[muscle['short']]}")
    lines.append("points = [")
    for segment, offset in muscle["points"]:
        name = f"{side}_{segment[2:]}" if segment.startswith("r_") else segment
        values = ", ".join(f"{value:.4f}" for value in offset * mirror)
        lines.append(f'  {{ segment = "{name}", offset = [{values}] }},')
    lines += ["]", ""]
    return lines


if __name__ == "__main__":
    sys.stdout.write(main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("../shared/data/opensim")))
