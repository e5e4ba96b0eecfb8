"""Batch conversion of a mocap library: parallel, resumable, robust to bad files and entries, Dask."""

from __future__ import annotations

import json
import os
import shutil
import time

import pytest
from click.testing import CliRunner

from conftest import BVH_DIR
from support import hostile
from support.tools import require_tool
from vrz_cli.batch import BatchOptions, run_batch, worker_count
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
    require_tool("distributed")
    import distributed

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                                  dashboard_address=None) as cluster:
        out = tmp_path / "out"
        summary = run_batch([library], out, BatchOptions(import_options=ImportBvhOptions(skin=None),
                                                         scheduler=cluster.scheduler_address))
    assert sorted(record["status"] for record in summary.records) == ["error", "ok", "ok"]
    assert (out / "subject16" / "16_41" / "16_41.usda").is_file()


def test_jobs_are_capped_at_the_cpus_and_the_files(library, tmp_path, caplog):
    """``--jobs 4000`` on two files starts at most two workers, says so, and finishes like ``--jobs 2``."""
    cpus = len(os.sched_getaffinity(0))
    assert worker_count(4000, 2) == min(2, cpus)
    assert worker_count(4000, 10_000) == cpus
    assert worker_count(1, 5) == 1
    two = tmp_path / "two"
    two.mkdir()
    shutil.copy(BVH_DIR / "35_17.bvh", two)
    shutil.copy(BVH_DIR / "cmu16" / "16_41.bvh", two)
    started = time.perf_counter()
    result = CliRunner().invoke(cli, ["import-bvh", str(two), "-o", str(tmp_path / "out"), "--skin", "none", "--jobs", "4000"])
    elapsed = time.perf_counter() - started
    assert result.exit_code == 0, result.stderr
    assert f"running {min(2, cpus)} worker process" in result.stderr and "not the 4000 asked for" in result.stderr
    assert elapsed < 30, f"--jobs 4000 on 2 files took {elapsed:.1f} s"
    assert sorted(p.name for p in (tmp_path / "out").iterdir() if p.is_dir()) == ["16_41", "35_17"]


def test_uncapped_jobs_say_nothing(library, tmp_path):
    result = CliRunner().invoke(cli, ["import-bvh", str(library), "-o", str(tmp_path / "out"), "--skin", "none", "--jobs", "1"])
    assert "worker process" not in result.stderr


def test_entries_that_are_not_readable_files_are_failed_records(library, tmp_path):
    """A FIFO, a dangling link, a link loop, a device or an unreadable file named *.bvh: a record each, never a hang."""
    hostile.fifo(library / "pipe.bvh")
    hostile.dangling_link(library / "gone.bvh")
    hostile.link_loop(library / "loop.bvh")
    hostile.character_device(library / "zero.bvh")
    hostile.unreadable_file(library / "secret.bvh")
    out = tmp_path / "out"
    started = time.perf_counter()
    result = CliRunner().invoke(cli, ["import-bvh", str(library), "-o", str(out), "--skin", "none", "--jobs", "2"])
    assert time.perf_counter() - started < 60
    assert result.exit_code == 1
    assert "6 of 8 files failed" in result.stderr
    records = {record["input"].rsplit("/", 1)[-1]: record for record in _manifest(out / "manifest.jsonl")}
    assert set(records) == {"16_41.bvh", "35_17.bvh", "broken.bvh", "pipe.bvh", "gone.bvh", "loop.bvh", "zero.bvh", "secret.bvh"}
    assert records["16_41.bvh"]["status"] == records["35_17.bvh"]["status"] == "ok", "the batch carries on"
    reasons = {name: records[name]["error"] for name in ("pipe.bvh", "gone.bvh", "loop.bvh", "zero.bvh", "secret.bvh")}
    assert reasons["pipe.bvh"].startswith("not a regular file (a FIFO)")
    assert reasons["gone.bvh"].startswith("dangling symbolic link")
    assert reasons["loop.bvh"].startswith("cannot read: Too many levels of symbolic links")
    assert reasons["zero.bvh"].startswith("not a regular file (a character device)")
    assert reasons["secret.bvh"].startswith("permission denied")
    for name, reason in reasons.items():
        assert records[name]["status"] == "error" and reason.endswith(f"{name})"), reason
        assert f"vrz import-bvh: error: {reason}" in result.stderr
        assert not (out / name.removesuffix(".bvh")).exists()
    assert "internal error" not in result.stderr and "Traceback" not in result.stderr


@pytest.mark.parametrize("make", [hostile.fifo, hostile.character_device, hostile.dangling_link, hostile.unreadable_file])
def test_one_explicit_entry_that_is_not_a_readable_file_is_a_usage_error(tmp_path, make):
    entry = make(tmp_path / "take.bvh")
    result = CliRunner().invoke(cli, ["import-bvh", str(entry), "-o", str(tmp_path / "out"), "--skin", "none"])
    assert result.exit_code == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("vrz import-bvh: error: ") and str(entry) in lines[0], result.stderr
    assert not (tmp_path / "out" / "take").exists()


def test_one_explicit_file_with_an_existing_output_is_a_usage_error(tmp_path):
    args = ["import-bvh", str(BVH_DIR / "35_17.bvh"), "-o", str(tmp_path), "--skin", "none"]
    assert CliRunner().invoke(cli, args).exit_code == 0
    again = CliRunner().invoke(cli, args)
    assert again.exit_code == 2
    assert "use --force to replace it" in again.stderr
    assert CliRunner().invoke(cli, [*args, "--force"]).exit_code == 0
