"""Exports keep what came in: textures in their source format, meshopt on request, tangents for normal maps.

Every shared character is imported and exported; the Khronos validator must
report 0 errors and 0 warnings, and tinygltf (an independent loader) must load
each uncompressed export. Compressed exports are decoded again and compared
with the uncompressed export accessor by accessor.
"""

from __future__ import annotations

import json
import os
import struct
from pathlib import Path

import numpy as np
import pytest

from support.cli_tools import run
from support.gltf_tools import assert_valid_glb
from support.tools import require_data, require_tool
from vrz_cli.export_gltf import ExportGltfOptions, export_gltf
from vrz_cli.import_character import import_character
from vrz_cli.io.gltf.meshopt import decode_meshopt_document
from vrz_cli.io.gltf.read import accessor_array, read_gltf
from vrz_cli.io.gltf.validator import validate_gltf

DATA_ROOT = Path(os.environ.get("VRZ_TEST_DATA", "/work/shared/data")) / "gltf"
VALID = DATA_ROOT / "valid" / "Asian_F_1_Casual.glb"
CHARACTERS = sorted(path for path in DATA_ROOT.rglob("*") if path.suffix in (".glb", ".gltf", ".vrm"))


def glb_json(path: Path) -> dict:
    data = path.read_bytes()
    (length,) = struct.unpack("<I", data[12:16])
    return json.loads(data[20:20 + length])


@pytest.fixture(scope="module")
def valid_asset(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("valid") / "valid"
    import_character(require_data(VALID), folder)
    return folder


@pytest.fixture(scope="module")
def valid_exports(valid_asset, tmp_path_factory) -> dict[str, Path]:
    require_tool("gltf-validator")
    folder = tmp_path_factory.mktemp("exports")
    outputs = {}
    for label, options in (("keep", {}), ("meshopt", {"compress": "meshopt"}), ("png", {"textures": "png"})):
        outputs[label] = folder / f"{label}.glb"
        result = export_gltf(valid_asset, outputs[label], ExportGltfOptions(validate=True, **options))
        assert (result.validator_errors, result.validator_warnings) == (0, 0), label
    return outputs


def test_valid_export_keeps_webp_and_writes_tangents(valid_exports):
    path = valid_exports["keep"]
    report, counts = assert_valid_glb(path)
    assert report.warnings == 0 and counts["meshes"] == 7
    document = glb_json(path)
    assert {image["mimeType"] for image in document["images"]} == {"image/webp"}
    assert "EXT_texture_webp" in document["extensionsRequired"]
    assert all("source" not in texture and "EXT_texture_webp" in texture["extensions"] for texture in document["textures"])
    assert "EXT_meshopt_compression" not in document.get("extensionsUsed", [])
    doc = read_gltf(path)
    for mesh in document["meshes"]:
        for primitive in mesh["primitives"]:
            attributes = primitive["attributes"]
            tangents = accessor_array(doc, attributes["TANGENT"]).astype(np.float64)
            normals = accessor_array(doc, attributes["NORMAL"]).astype(np.float64)
            assert np.allclose(np.linalg.norm(tangents[:, :3], axis=1), 1.0, atol=1e-5)
            assert set(np.unique(tangents[:, 3])) <= {-1.0, 1.0}
            assert np.abs(np.sum(tangents[:, :3] * normals, axis=1)).max() < 1e-4
    # The WebP sources (277 kB) instead of PNGs (3.8 MB): well under the 10.5 MB of a PNG export.
    assert path.stat().st_size < 8_000_000 < valid_exports["png"].stat().st_size


def test_valid_png_export_has_png_images_only(valid_exports):
    report, _ = assert_valid_glb(valid_exports["png"])
    document = glb_json(valid_exports["png"])
    assert {image["mimeType"] for image in document["images"]} == {"image/png"}
    assert "EXT_texture_webp" not in document.get("extensionsUsed", [])


def test_valid_meshopt_export_decodes_to_the_plain_export(valid_exports):
    compressed, plain = valid_exports["meshopt"], valid_exports["keep"]
    report = validate_gltf(compressed)
    assert (report.errors, report.warnings) == (0, 0)
    document = glb_json(compressed)
    assert document["extensionsRequired"] == ["EXT_meshopt_compression", "EXT_texture_webp"]
    assert document["buffers"][1] == {"byteLength": document["buffers"][1]["byteLength"],
                                      "extensions": {"EXT_meshopt_compression": {"fallback": True}}}
    # Measured 3.81 MB against 7.52 MB plain (lossless codecs on float32 data).
    assert compressed.stat().st_size < 0.6 * plain.stat().st_size
    decoded, reference = decode_meshopt_document(read_gltf(compressed)), read_gltf(plain)
    assert len(decoded.json["accessors"]) == len(reference.json["accessors"])
    triangle_indices = {primitive["indices"] for mesh in reference.json["meshes"] for primitive in mesh["primitives"]}

    def canonical(values):
        # The triangle codec may start a triangle at another corner (same winding).
        triangles = values.reshape(-1, 3).astype(np.int64)
        rows = np.arange(len(triangles))[:, None]
        return triangles[rows, (np.argmin(triangles, axis=1)[:, None] + np.arange(3)) % 3]

    for index in range(len(reference.json["accessors"])):
        expected, got = accessor_array(reference, index), accessor_array(decoded, index)
        if index in triangle_indices:
            assert np.array_equal(canonical(expected), canonical(got)), index
        else:
            assert np.array_equal(expected, got), index


@pytest.mark.parametrize("source", CHARACTERS, ids=[path.name for path in CHARACTERS])
def test_every_shared_character_exports_without_errors_or_warnings(source, tmp_path):
    require_tool("gltf-validator", "tinygltf")
    asset = tmp_path / "asset"
    import_character(source, asset)
    for options in ({}, {"compress": "meshopt"}):
        output = tmp_path / f"out_{len(options)}.glb"
        result = export_gltf(asset, output, ExportGltfOptions(validate=True, **options))
        assert (result.validator_errors, result.validator_warnings) == (0, 0), (source.name, options)
        if not options:
            assert_valid_glb(output)


def test_cli_flags_and_their_defaults(valid_asset, tmp_path):
    require_tool("gltf-validator")
    help_text = run("export-gltf", "--help").output
    assert "--compress [none|meshopt]" in help_text and "--textures [keep|png|webp]" in help_text
    assert "default: none" in help_text and "default: keep" in help_text
    output = tmp_path / "cli.glb"
    result = run("export-gltf", valid_asset, "-o", output, "--compress", "meshopt", "--textures", "webp", "--validate")
    assert result.exit_code == 0, result.output
    assert "0 errors, 0 warnings" in result.output
    document = glb_json(output)
    assert "EXT_meshopt_compression" in document["extensionsRequired"]
    assert {image["mimeType"] for image in document["images"]} == {"image/webp"}


@pytest.mark.parametrize(("flag", "value"), [("--compress", "draco"), ("--textures", "ktx2")])
def test_cli_refuses_unknown_values(valid_asset, tmp_path, flag, value):
    result = run("export-gltf", valid_asset, "-o", tmp_path / "bad.glb", flag, value)
    assert result.exit_code == 2 and not (tmp_path / "bad.glb").exists()
    assert value in result.stderr


@pytest.mark.parametrize(("field", "value"), [("compress", "zip"), ("textures", "gif")])
def test_library_refuses_unknown_values_before_writing(valid_asset, tmp_path, field, value):
    from vrz_cli.errors import UsageError

    with pytest.raises(UsageError, match=f"{field} must be one of") as caught:
        export_gltf(valid_asset, tmp_path / "bad.glb", ExportGltfOptions(validate=False, **{field: value}))
    assert caught.value.parameters == (field,) and not (tmp_path / "bad.glb").exists()


def test_three_js_draws_the_compressed_export_as_the_plain_one(valid_exports, tmp_path):
    """three.js (GLTFLoader with its meshopt decoder and WebP) as the second loader of the compressed file."""
    from vrz_cli.io.gltf.pictures import PictureJob, render_pictures
    from vrz_cli.io.textures import read_image

    jobs = [PictureJob(glb=valid_exports[label], output=tmp_path / f"{label}.png", times=(0.0,), framing=framing,
                       width=240, height=300) for label in ("keep", "meshopt") for framing in ("figure", "face")]
    reports = render_pictures(jobs)
    for plain, compressed in zip(reports[0::2], reports[1::2]):
        assert plain["frames"] == compressed["frames"]
    assert reports[0]["frames"][0]["lowest_y"] == pytest.approx(0.0, abs=0.01)
    assert reports[0]["frames"][0]["top_y"] == pytest.approx(1.72, abs=0.03)
    for framing in ("figure", "face"):
        images = [read_image(job.output)[0][:, :, :3].astype(np.int64) for job in jobs if job.framing == framing]
        # Lossless codecs: the same picture, up to the renderer's own noise.
        assert np.abs(images[0] - images[1]).mean() < 0.5, framing
        # And a picture of a figure, not an empty page: skin and shirt cover much of it.
        assert np.mean(np.abs(images[0] - np.array([0x9A, 0xA3, 0xAD])).sum(axis=2) > 60) > 0.1, framing
