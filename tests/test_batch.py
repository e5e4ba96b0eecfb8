"""Batch conversion of a mocap library: parallel, resumable, robust to bad files, Dask."""

from __future__ import annotations

import json
import shutil

import pytest
from click.testing import CliRunner

from conftest import BVH_DIR
from vrz_cli.batch import BatchOptions, run_batch
from vrz_cli.cli import cli
from vrz_cli.import_bvh import ImportBvhOptions


@pytest.fixture()
def library(tmp_path):
    """A small library: two good clips in nested folders and one bad file."""
    root = tmp_path / "library"
    (root / "subject16").mkdir(parents=True)
    (root / "subject35").mkdir()
    shutil.copy(BVH_DIR / "cmu16" / "16_41.bvh", root / "subject16")
    shutil.copy(BVH_DIR / "35_17.bvh", root / "subject35")
    (root / "subject35" / "broken.bvh").write_text("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n")
    (root / "notes.txt").write_text("not a bvh")
    return root


def _manifest(path):
    return [json.loads(line) for line in path.read_text().splitlines()]


def test_batch_carries_on_and_reports(library, tmp_path):
    out = tmp_path / "out"
    summary = run_batch([library], out, BatchOptions(import_options=ImportBvhOptions(skin=None), jobs=2, glb=True))
    statuses = {record["input"].rsplit("/", 1)[-1]: record["status"] for record in summary.records}
    assert statuses == {"16_41.bvh": "ok", "35_17.bvh": "ok", "broken.bvh": "error"}
    assert (out / "subject16" / "16_41" / "16_41.usda").is_file()
    assert (out / "subject35" / "35_17" / "35_17.glb").is_file()
    assert not (out / "subject35" / "broken").exists(), "nothing half-written for the bad file"
    records = _manifest(out / "manifest.jsonl")
    assert [r["status"] for r in records] == ["ok", "ok", "error"]
    good = next(r for r in records if r["input"].endswith("16_41.bvh"))
    assert good["frames"] == 161 and good["seconds"] == pytest.approx(161 / 120) and good["convention"] == "cmu-mb"
    assert len(good["outputs"]) == 2
    bad = next(r for r in records if r["status"] == "error")
    assert "broken.bvh:4" in bad["error"]


def test_batch_is_resumable(library, tmp_path):
    out = tmp_path / "out"
    options = BatchOptions(import_options=ImportBvhOptions(skin=None))
    run_batch([library], out, options)
    first_mtime = (out / "subject35" / "35_17" / "35_17.usda").stat().st_mtime_ns
    again = run_batch([library], out, options)
    statuses = sorted(record["status"] for record in again.records)
    assert statuses == ["error", "skipped", "skipped"]
    assert (out / "subject35" / "35_17" / "35_17.usda").stat().st_mtime_ns == first_mtime
    forced = run_batch([library], out, BatchOptions(import_options=ImportBvhOptions(skin=None), force=True))
    assert sorted(record["status"] for record in forced.records) == ["error", "ok", "ok"]


def test_cli_batch_exit_code_and_manifest(library, tmp_path):
    out = tmp_path / "out"
    result = CliRunner().invoke(cli, ["import-bvh", str(library), "-o", str(out), "--skin", "none", "--jobs", "2"])
    assert result.exit_code == 1
    assert "1 of 3 files failed" in result.stderr
    assert "broken.bvh:4" in result.stderr
    assert "Traceback" not in result.stderr
    assert (out / "manifest.jsonl").is_file()


def test_batch_on_a_dask_local_cluster(library, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        out = tmp_path / "out"
        summary = run_batch([library], out, BatchOptions(import_options=ImportBvhOptions(skin=None),
                                                         scheduler=cluster.scheduler_address))
    assert sorted(record["status"] for record in summary.records) == ["error", "ok", "ok"]
    assert (out / "subject16" / "16_41" / "16_41.usda").is_file()
