"""``vrz bake-muscles`` end to end: the H-Anim LOA-2 reference, a CMU walk retargeted onto it, the sample muscle file."""

from __future__ import annotations

import csv
import filecmp
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from pxr import Gf, Sdf, Usd, UsdGeom
from support.cli_tools import REPO, run, single_error_line

from vrz_cli.core.muscle_deform import mesh_volume
from vrz_cli.hanim_skeleton import HanimSkeletonOptions, hanim_skeleton
from vrz_cli.import_bvh import ImportBvhOptions, import_bvh
from vrz_cli.retarget import retarget

SAMPLE_MUSCLES = REPO / "samples" / "muscles" / "hanim_loa2.toml"
WALK = REPO / "samples" / "bvh" / "walk_35_01.bvh"


@pytest.fixture(scope="module")
def walk(tmp_path_factory) -> Path:
    """The LOA-2 reference with the CMU 35_01 walk retargeted onto it."""
    folder = tmp_path_factory.mktemp("muscles")
    hanim_skeleton(folder / "ref", HanimSkeletonOptions(loa=2))
    source = import_bvh(WALK, folder / "src", ImportBvhOptions()).asset_path
    retarget(source, folder / "ref", folder / "walk")
    return folder / "walk"


@pytest.fixture(scope="module")
def baked(walk, tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("baked") / "baked"
    result = run("bake-muscles", walk, "--muscles", SAMPLE_MUSCLES, "--report", "-o", out)
    assert result.exit_code == 0, result.stderr
    assert "52 muscles baked" in result.stdout
    return out


def _stage(asset: Path):
    return Usd.Stage.Open(str(asset / f"{asset.name}.usda"))


def _action_lines(stage):
    return [prim for prim in stage.Traverse() if prim.GetTypeName() == "ActionLine"]


def _mesh_volumes(stage, mesh_prim) -> tuple[float, np.ndarray]:
    """Rest volume and the divergence-theorem volume at every time sample, from the stored points and xformOps."""
    mesh = UsdGeom.Mesh(mesh_prim)
    points = np.array(mesh.GetPointsAttr().Get(), dtype=np.float64)
    triangles = np.array(mesh.GetFaceVertexIndicesAttr().Get(), dtype=np.int64).reshape(-1, 3)
    xform = UsdGeom.Xformable(mesh_prim)
    times = xform.GetOrderedXformOps()[0].GetAttr().GetTimeSamples()
    volumes = []
    for time in times:
        matrix = np.array(xform.GetLocalTransformation(Usd.TimeCode(time)), dtype=np.float64).T  # column vectors
        moved = points @ matrix[:3, :3].T + matrix[:3, 3]
        volumes.append(mesh_volume(moved, triangles))
    return float(mesh_volume(points, triangles)), np.array(volumes)


def test_bake_writes_the_musculature_layer_only(walk, baked):
    for name in ("skeleton.usda", "integument.usda", "speech.usda", "graph.usda"):
        assert filecmp.cmp(walk / name, baked / name, shallow=False), name
    motion = [path.name for path in walk.glob("motion.*")]
    assert motion and all(filecmp.cmp(walk / name, baked / name, shallow=False) for name in motion)
    assert not filecmp.cmp(walk / "musculature.usda", next(baked.glob("musculature.*")), shallow=False)


def test_every_action_line_has_samples_per_frame(baked):
    stage = _stage(baked)
    lines = _action_lines(stage)
    assert len(lines) == 52
    clip = [prim for prim in stage.Traverse() if prim.GetTypeName() == "SkelAnimation"][0]
    frames = len(clip.GetAttribute("rotations").GetTimeSamples())
    for prim in lines:
        for name in ("muscle:length", "muscle:force", "muscle:scale", "muscle:velocity"):
            assert len(prim.GetAttribute(name).GetTimeSamples()) == frames, (prim.GetName(), name)
        scales = np.array([prim.GetAttribute("muscle:scale").Get(t) for t in prim.GetAttribute("muscle:scale").GetTimeSamples()])
        assert np.max(np.abs(np.prod(scales, axis=1) - 1.0)) < 1e-6
        geometry = prim.GetRelationship("muscle:geometry").GetTargets()
        assert len(geometry) == 1 and stage.GetPrimAtPath(geometry[0]).IsA(UsdGeom.Mesh)


def test_volume_preserved_at_every_frame_for_every_muscle(baked):
    stage = _stage(baked)
    meshes = [prim for prim in stage.Traverse() if prim.IsA(UsdGeom.Mesh) and "/Musculature/" in str(prim.GetPath())]
    assert len(meshes) == 52
    stretched = 0
    for prim in meshes:
        rest, volumes = _mesh_volumes(stage, prim)
        assert rest > 0
        assert np.max(np.abs(volumes - rest)) / rest < 1e-9, prim.GetName()
        scales = np.array(UsdGeom.Xformable(prim).GetOrderedXformOps()[2].GetAttr().Get(Usd.TimeCode(0)))
        stretched += abs(scales[2] - 1.0) > 1e-3
    assert stretched > 20  # the walk really stretches them


def test_leg_muscles_bulge_when_they_shorten(baked):
    stage = _stage(baked)
    prim = [p for p in _action_lines(stage) if p.GetName() == "r_vas_lat"][0]
    attribute = prim.GetAttribute("muscle:scale")
    scales = np.array([attribute.Get(t) for t in attribute.GetTimeSamples()], dtype=np.float64)
    lengths = np.array([prim.GetAttribute("muscle:length").Get(t) for t in attribute.GetTimeSamples()])
    # The knee flexes during the swing: the vastus lengthens and thins, then shortens and bulges.
    assert scales[:, 2].max() > 1.05 and scales[:, 0].min() < 0.98
    assert np.corrcoef(lengths, scales[:, 2])[0, 1] > 0.999
    np.testing.assert_allclose(scales[:, 0], 1.0 / np.sqrt(scales[:, 2]), rtol=1e-6)


def test_report_png_and_csv(baked):
    png = (baked / "muscle-report.png").read_bytes()
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    width, height = int.from_bytes(png[16:20], "big"), int.from_bytes(png[20:24], "big")
    assert (width, height) == (1000, 700)
    rows = list(csv.DictReader((baked / "muscle-report.csv").open()))
    stage = _stage(baked)
    frames = len(_action_lines(stage)[0].GetAttribute("muscle:length").GetTimeSamples())
    assert len(rows) == 52 * frames
    first = [row for row in rows if row["muscle"] == "r_soleus"]
    length = _action_lines(stage)[[p.GetName() for p in _action_lines(stage)].index("r_soleus")].GetAttribute("muscle:length")
    np.testing.assert_allclose([float(row["length_m"]) for row in first],
                               [length.Get(t) for t in length.GetTimeSamples()], rtol=1e-6)


def test_export_gltf_has_animated_muscle_nodes_and_validates(baked, tmp_path):
    glb = tmp_path / "baked.glb"
    result = run("export-gltf", baked, "-o", glb, "--validate")
    assert result.exit_code == 0, result.stderr
    assert "validator: 0 errors" in result.stdout
    from vrz_cli.io.gltf.read import read_gltf

    document = read_gltf(glb).json
    muscles = [index for index, node in enumerate(document["nodes"]) if node.get("extras", {}).get("vrz", {}).get("muscle")]
    assert len(muscles) == 52
    animated = {(channel["target"]["node"], channel["target"]["path"]) for channel in document["animations"][0]["channels"]}
    assert all((node, path) in animated for node in muscles for path in ("translation", "rotation", "scale"))


def test_info_lists_muscles_with_rest_length_and_force_range(baked):
    result = run("info", baked)
    assert result.exit_code == 0, result.stderr
    lines = [line for line in result.stdout.splitlines() if line.startswith("muscle r_soleus:")]
    assert lines and "rest length" in lines[0] and " N over " in lines[0]
    summary = json.loads(run("info", baked, "--json").stdout)
    soleus = [m for m in summary["muscles"] if m["name"] == "r_soleus"][0]
    assert soleus["restLength"] > 0.1 and soleus["forceMin"] < soleus["forceMax"]


def test_validate_passes_and_catches_broken_bakes(baked, tmp_path):
    assert run("validate", baked).exit_code == 0
    broken = tmp_path / "broken"
    shutil.copytree(baked, broken)
    (broken / "baked.usda").rename(broken / "broken.usda")
    layer = Sdf.Layer.FindOrOpen(str(next(broken.glob("musculature.*"))))
    line = next(path for path in _paths(layer) if path.name == "r_soleus" and "ActionLines" in str(path))
    layer.SetTimeSample(line.AppendProperty("muscle:scale"), 3.0, Gf.Vec3f(2.0, 2.0, 2.0))
    layer.GetPrimAtPath(line).relationships["muscle:geometry"].targetPathList.explicitItems = [line]
    layer.Save()
    result = run("validate", broken, "--json")
    assert result.exit_code == 1
    findings = {(item["check"], item["message"].split(" (")[0]) for item in json.loads(result.stdout)}
    assert ("muscle-samples", "muscle:scale does not preserve volume") in findings
    assert any(check == "action-line-attachments" and "not a Mesh" in message for check, message in findings)


def _paths(layer):
    found = []
    layer.Traverse(layer.pseudoRoot.path, lambda path: found.append(path) if path.IsPrimPath() else None)
    return found


@pytest.mark.parametrize("mesh", ["ellipsoid", "fan", "none"])
def test_modes(walk, tmp_path, mesh):
    out = tmp_path / f"baked_{mesh}"
    result = run("bake-muscles", walk, "--muscles", SAMPLE_MUSCLES, "--mesh", mesh, "-o", out)
    assert result.exit_code == 0, result.stderr
    stage = _stage(out)
    meshes = [prim for prim in stage.Traverse() if prim.IsA(UsdGeom.Mesh) and "/Musculature/" in str(prim.GetPath())]
    if mesh == "none":
        assert not meshes and "action lines only" in result.stdout
        assert len(_action_lines(stage)[0].GetAttribute("muscle:force").GetTimeSamples()) > 10
        return
    assert len(meshes) == 52
    for prim in meshes[::7]:
        rest, volumes = _mesh_volumes(stage, prim)
        assert np.max(np.abs(volumes - rest)) / rest < 1e-9, prim.GetName()


def test_rebake_in_place_keeps_the_muscles(baked, tmp_path):
    again = tmp_path / "again"
    shutil.copytree(baked, again)
    (again / "baked.usda").rename(again / "again.usda")
    result = run("bake-muscles", again, "--mesh", "ellipsoid", "-o", again)
    assert result.exit_code == 0, result.stderr
    stage = _stage(again)
    assert len(_action_lines(stage)) == 52
    scope = stage.GetPrimAtPath(stage.GetDefaultPrim().GetPath().AppendPath("Musculature/Meshes"))
    assert scope.GetCustomDataByKey("vrz:muscleBake")["mode"] == "ellipsoid"
    assert len(scope.GetChildren()) == 52


def test_meshes_from_a_glb(walk, tmp_path):
    import trimesh

    from vrz_cli import hanim

    reference = hanim.reference_skeleton(2)
    at = dict(zip(reference.joint_names, reference.rest_positions))
    # A closed, rather lumpy mesh for the right vastus lateralis, placed along the thigh at rest.
    sphere = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    sphere.apply_scale((0.03, 0.18, 0.04))
    sphere.apply_translation(0.5 * (at["r_hip"] + at["r_knee"]) + np.array([-0.04, 0.0, 0.0]))
    scene = trimesh.Scene()
    scene.add_geometry(sphere, node_name="r_vas_lat", geom_name="r_vas_lat")
    glb = tmp_path / "muscles.glb"
    glb.write_bytes(scene.export(file_type="glb"))
    out = tmp_path / "from_glb"
    result = run("bake-muscles", walk, "--muscles", SAMPLE_MUSCLES, "--mesh", glb, "-o", out)
    assert result.exit_code == 0, result.stderr
    assert "have no mesh" in result.stderr  # the other 51 get generated ones, and are named
    stage = _stage(out)
    prim = stage.GetPrimAtPath(stage.GetDefaultPrim().GetPath().AppendPath("Musculature/Meshes/r_vas_lat"))
    assert len(UsdGeom.Mesh(prim).GetPointsAttr().Get()) == len(sphere.vertices)
    rest, volumes = _mesh_volumes(stage, prim)
    np.testing.assert_allclose(rest, sphere.volume, rtol=1e-5)
    assert np.max(np.abs(volumes - rest)) / rest < 1e-9


# -- bad input ---------------------------------------------------------------------
def _muscle_file(tmp_path, body: str) -> Path:
    path = tmp_path / "muscles.toml"
    path.write_text('format = "vrz-muscles"\nversion = 1\n' + body)
    return path


def test_missing_segment_names_muscle_and_segment(walk, tmp_path):
    muscles = _muscle_file(tmp_path, '[[muscle]]\nname = "r_wing"\npoints = [\n  { segment = "r_thigh", offset = [0, 0, 0] },\n'
                                     '  { segment = "r_wing_bone", offset = [0, 0.1, 0] },\n]\n')
    out = tmp_path / "out"
    result = run("bake-muscles", walk, "--muscles", muscles, "-o", out)
    assert result.exit_code == 1
    line = single_error_line(result, "bake-muscles")
    assert "'r_wing'" in line and "'r_wing_bone'" in line and "muscles.toml:4" in line
    assert not out.exists()


def test_zero_length_line_names_muscle_and_frame(walk, tmp_path):
    muscles = _muscle_file(tmp_path, '[[muscle]]\nname = "r_nothing"\npoints = [\n  { segment = "r_thigh", offset = [0, -0.1, 0] },\n'
                                     '  { segment = "r_thigh", offset = [0, -0.1, 0] },\n]\n')
    out = tmp_path / "out"
    result = run("bake-muscles", walk, "--muscles", muscles, "-o", out)
    assert result.exit_code == 1
    line = single_error_line(result, "bake-muscles")
    assert "'r_nothing'" in line and "rest pose" in line and "degenerate" in line
    assert not out.exists()


def test_nan_in_the_motion_names_muscle_and_frame(walk, tmp_path):
    bad = tmp_path / "bad"
    shutil.copytree(walk, bad)
    (bad / "walk.usda").rename(bad / "bad.usda")
    stage = Usd.Stage.Open(str(bad / "bad.usda"))
    clip = [prim for prim in stage.Traverse() if prim.GetTypeName() == "SkelAnimation"][0]
    translations = clip.GetAttribute("translations")
    times = translations.GetTimeSamples()
    motion_layer = next(layer for layer in stage.GetLayerStack() if Path(layer.identifier).stem == "motion")
    stage.SetEditTarget(motion_layer)
    values = list(translations.Get(times[7]))
    joints = list(clip.GetAttribute("joints").Get())
    knee = next(index for index, joint in enumerate(joints) if joint.endswith("r_knee"))
    values[knee] = Gf.Vec3f(float("nan"), 0.0, 0.0)
    translations.Set(values, times[7])
    motion_layer.Save()
    before = (bad / "musculature.usda").read_bytes()
    result = run("bake-muscles", bad, "--muscles", SAMPLE_MUSCLES, "-o", bad)
    assert result.exit_code == 1
    line = single_error_line(result, "bake-muscles")
    assert "at frame 7" in line and "not a number" in line and "muscle 'r_" in line
    assert (bad / "musculature.usda").read_bytes() == before  # in place: nothing written
    assert not (bad / "muscle-report.png").exists()


def test_asset_without_muscles_needs_a_file(walk, tmp_path):
    result = run("bake-muscles", walk, "-o", tmp_path / "out")
    assert result.exit_code == 1
    assert "--muscles" in single_error_line(result, "bake-muscles")


@pytest.mark.parametrize("body,expected", [
    ('[[muscle]]\nname = "a"\npoints = [{ segment = "r_thigh", offset = [0, 0, 0] }]\n', "2 to 64 points"),
    ('[[muscle]]\nname = "a"\ncolour = "red"\n', "unknown key 'colour'"),
    ('[[muscle]]\nname = "a"\nshape = "round"\npoints = []\n', "shape must be one of"),
    ('[[muscle]]\nname = "a"\npoints = [{ segment = "r_thigh", offset = [0, 0] }, { segment = "r_calf", offset = [0, 0, 0] }]\n',
     "offset must be 3 finite numbers"),
    ('[[muscle\n', "invalid TOML"),
])
def test_bad_muscle_files(walk, tmp_path, body, expected):
    result = run("bake-muscles", walk, "--muscles", _muscle_file(tmp_path, body), "-o", tmp_path / "out")
    assert result.exit_code == 1
    assert expected in single_error_line(result, "bake-muscles")
    assert not (tmp_path / "out").exists()


def test_usage_errors(baked, walk, tmp_path):
    result = run("bake-muscles", walk, "--muscles", SAMPLE_MUSCLES, "--mesh", "cube", "-o", tmp_path / "out")
    assert result.exit_code == 2 and "--mesh" in single_error_line(result, "bake-muscles")
    result = run("bake-muscles", walk, "--muscles", SAMPLE_MUSCLES, "-o", baked)
    assert result.exit_code == 2 and "--force" in single_error_line(result, "bake-muscles")
    result = run("bake-muscles", walk, "--muscles", SAMPLE_MUSCLES, "--report-muscles", "r_wing", "-o", tmp_path / "out")
    assert result.exit_code == 2 and "'r_wing'" in single_error_line(result, "bake-muscles")
    assert not (tmp_path / "out").exists()
    result = run("bake-muscles", walk, "--muscles", SAMPLE_MUSCLES, "--clip", "nope", "-o", tmp_path / "out")
    assert result.exit_code == 2 and "'nope'" in single_error_line(result, "bake-muscles")


def test_open_glb_mesh_is_refused(walk, tmp_path):
    import trimesh

    sphere = trimesh.creation.icosphere(subdivisions=1, radius=0.05)
    opened = trimesh.Trimesh(sphere.vertices, sphere.faces[:-3], process=False)
    scene = trimesh.Scene()
    scene.add_geometry(opened, node_name="r_soleus", geom_name="r_soleus")
    glb = tmp_path / "open.glb"
    glb.write_bytes(scene.export(file_type="glb"))
    result = run("bake-muscles", walk, "--muscles", SAMPLE_MUSCLES, "--mesh", glb, "-o", tmp_path / "out")
    assert result.exit_code == 1
    assert "'r_soleus' is not closed" in single_error_line(result, "bake-muscles")


def _gait_motion(path: Path, model) -> Path:
    """A small OpenSim coordinates file: the right leg swings, the knee bends (degrees), 2 s at 60 Hz."""
    names = [coordinate.name for coordinate in model.kinematics.coordinates]
    lines = ["gait", "version=1", "nRows=120", f"nColumns={len(names) + 1}", "inDegrees=yes", "endheader",
             "time\t" + "\t".join(names)]
    for time in np.arange(120) / 60.0:
        values = dict.fromkeys(names, 0.0)
        values.update(pelvis_ty=0.95, hip_flexion_r=30 * np.sin(np.pi * time), knee_angle_r=-40 * (1 - np.cos(np.pi * time)),
                      ankle_angle_r=10 * np.sin(np.pi * time))
        lines.append("\t".join(f"{value:.6f}" for value in [time, *(values[name] for name in names)]))
    path.write_text("\n".join(lines) + "\n")
    return path


def test_opensim_model_bakes_without_a_muscle_file(shared_data, tmp_path):
    from vrz_cli.io.osim import read_osim

    model_path = shared_data / "opensim" / "gait2392_thelen2003muscle.osim"
    motion = _gait_motion(tmp_path / "gait.mot", read_osim(model_path))
    asset = tmp_path / "gait"
    assert run("import-osim", model_path, "--motion", motion, "-o", asset).exit_code == 0
    out = tmp_path / "gait_baked"
    result = run("bake-muscles", asset, "-o", out)
    assert result.exit_code == 0, result.stderr
    assert "92 muscles baked over 120 frames" in result.stdout
    stage = _stage(out)
    lines = {prim.GetName(): prim for prim in _action_lines(stage)}
    assert len(lines) == 92
    # The knee flexes: the vasti lengthen, and at the first frame (the default pose) the force is the rest force 0.
    vastus = lines["vas_lat_r"].GetAttribute("muscle:length")
    lengths = np.array([vastus.Get(t) for t in vastus.GetTimeSamples()])
    assert lengths.max() - lengths.min() > 0.02
    rest = lines["vas_lat_l"].GetAttribute("muscle:force")
    assert abs(rest.Get(0.0)) < 1e-3  # the left leg stays at the default pose
    for prim in [p for p in stage.Traverse() if p.IsA(UsdGeom.Mesh)][::10]:
        rest_volume, volumes = _mesh_volumes(stage, prim)
        assert np.max(np.abs(volumes - rest_volume)) / rest_volume < 1e-9
    assert run("validate", out).exit_code == 0


def test_errors_name_the_given_asset_not_its_staged_copy(tmp_path, shared_data):
    asset = tmp_path / "still"
    assert run("import-osim", shared_data / "opensim" / "arm26.osim", "-o", asset).exit_code == 0
    result = run("bake-muscles", asset, "-o", tmp_path / "out")
    assert result.exit_code == 1
    line = single_error_line(result, "bake-muscles")
    assert "no clips" in line and f"({asset / 'still.usda'})" in line


def test_site_on_a_missing_joint_names_muscle_and_joint(baked, tmp_path):
    broken = tmp_path / "nojoint"
    shutil.copytree(baked, broken)
    (broken / "baked.usda").rename(broken / "nojoint.usda")
    layer = Sdf.Layer.FindOrOpen(str(next(broken.glob("musculature.*"))))
    site = next(path for path in _paths(layer) if path.name.startswith("r_soleus_origin"))
    layer.GetAttributeAtPath(site.AppendProperty("hanim:joint")).default = "r_wing"
    layer.Save()
    before = next(broken.glob("musculature.*")).read_bytes()
    result = run("bake-muscles", broken, "-o", broken)
    assert result.exit_code == 1
    line = single_error_line(result, "bake-muscles")
    assert "'r_soleus'" in line and "'r_wing'" in line
    assert next(broken.glob("musculature.*")).read_bytes() == before


def test_report_of_chosen_muscles(walk, tmp_path):
    out = tmp_path / "chosen"
    result = run("bake-muscles", walk, "--muscles", SAMPLE_MUSCLES, "--mesh", "none", "--report-muscles",
                 "r_soleus, l_soleus", "-o", out)
    assert result.exit_code == 0, result.stderr
    assert (out / "muscle-report.png").read_bytes().startswith(b"\x89PNG")
    assert run("validate", out).exit_code == 0  # the report files belong to the asset
    again = run("bake-muscles", walk, "--muscles", SAMPLE_MUSCLES, "--mesh", "none", "-o", out, "--force")
    assert again.exit_code == 0, again.stderr  # an asset with a report is still one vrz may replace


def test_in_place_rebake_without_report_drops_the_old_report(walk, tmp_path):
    out = tmp_path / "reported"
    assert run("bake-muscles", walk, "--muscles", SAMPLE_MUSCLES, "--mesh", "none", "--report", "-o", out).exit_code == 0
    assert (out / "muscle-report.csv").is_file()
    result = run("bake-muscles", out, "--mesh", "none", "-o", out)
    assert result.exit_code == 0, result.stderr
    assert not (out / "muscle-report.csv").exists() and not (out / "muscle-report.png").exists()


def test_a_bake_too_large_is_refused_before_anything_is_written(walk, tmp_path, monkeypatch):
    import vrz_cli.bake_muscles as step

    monkeypatch.setattr(step, "MAX_MUSCLE_FRAMES", 1000)
    out = tmp_path / "big"
    result = run("bake-muscles", walk, "--muscles", SAMPLE_MUSCLES, "-o", out)
    assert result.exit_code == 1
    assert "muscle-frames, more than 1000" in single_error_line(result, "bake-muscles")
    assert not out.exists()
