"""Speech-sync benchmark: the whole ``vrz speech-sync`` step per sentence length, stage by stage.

For each sentence length (words) it makes the bundled walk (imported with the
smooth mannequin, 31 joints) say ``--sentences`` random sentences drawn
(seeded) from the word list of ``bench_speech.py``, on the generated head
(``add_face``), with each engine: eSpeak NG in process and Festival through
its warm loopback server. Stages, in milliseconds per sentence:

* ``synthesis``: the engine call (eSpeak: load, ``espeak_Synth``, unload;
  Festival: the request round trip, wave file read included);
* ``phones``: the phone timeline (eSpeak: events to phones and the
  stop-closure correction) and the :class:`~vrz_cli.speech.tts.Utterance`;
* ``curves``: Cohen–Massaro viseme curves (with the visual lead's pre-roll)
  at the asset's 120 fps and the head's blend-shape weights;
* ``layer``: the speech layer written in place on the open asset (cleared,
  head generated, VisemeSetAPI, weights time samples, Speech and SpatialAudio
  prims, WAV, atomic save);
* ``glb``: ``export_gltf`` of the result without the validator (skin, morph
  targets, the clip with its ``weights`` channel).

*End to end* is synthesis + phones + curves + layer: USD and WAV ready to
play. Goals for an average 20-word sentence: 0.38 s with eSpeak NG (a
conversational pause), 0.6 s with a warm Festival server. The growth with
length is a least-squares line through the per-length means.
``speech_sync()`` as the command runs it (asset opened from disk, the
faces checked, then everything above but the GLB) is timed for 20 words too.

Usage::

    python benchmarks/bench_speech_sync.py                  # Markdown, 50 sentences per length
    python benchmarks/bench_speech_sync.py --sentences 3    # quick run
    python benchmarks/bench_speech_sync.py --json
"""

from __future__ import annotations

import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

BENCHMARKS = Path(__file__).resolve().parent
REPO = BENCHMARKS.parent
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(BENCHMARKS))

from bench_speech import parse_arguments, sentences_for  # noqa: E402  (benchmarks/bench_speech.py)
from machine import machine_details  # noqa: E402  (benchmarks/machine.py)
from vrz_cli.speech import tts
from vrz_cli.speech import espeak as tts_espeak
from vrz_cli.speech import festival as tts_festival
from vrz_cli.speech import visemes # noqa: E402
from vrz_cli.export_gltf import ExportGltfOptions, export_gltf  # noqa: E402
from vrz_cli.import_bvh import ImportBvhOptions, import_bvh  # noqa: E402
from vrz_cli.speech_sync import SpeechSyncOptions, speech_sync, write_speech  # noqa: E402
from vrz_cli.usd.stage import Asset  # noqa: E402

ENGINES = ("espeak", "festival-server")
STAGES = ("synthesis", "phones", "curves", "layer", "glb")
GOALS_SECONDS = {"espeak": 0.38, "festival-server": 0.6}
WALK = REPO / "samples" / "bvh" / "walk_35_01.bvh"


def espeak_utterance(text: str) -> tuple[tts.Utterance, float, float]:
    """The utterance and the seconds spent in synthesis and in phone timing."""
    started = time.perf_counter()
    with tts_espeak.EspeakSession() as session:
        samples, event_samples, event_symbols = session.synthesize_raw(text, tts_espeak.DEFAULT_VOICE)
        sample_rate = session.sample_rate
    synthesized = time.perf_counter()
    total_seconds = len(samples) / float(sample_rate)
    symbols, starts, ends = tts.contiguous_timeline(event_symbols, event_samples / float(sample_rate), total_seconds,
                                                    tts_espeak.PAUSE_SYMBOL)
    starts = tts_espeak.correct_stop_onsets(symbols, starts, samples, sample_rate, visemes.stop_mask(symbols, "espeak"))
    ends = np.append(starts[1:], total_seconds)
    chunk = tts.SynthesisChunk(symbols, starts, ends, samples, sample_rate, tts_espeak.DEFAULT_VOICE, "espeak")
    utterance = tts.join_chunks(text, "espeak", [chunk])
    return utterance, synthesized - started, time.perf_counter() - synthesized


def festival_utterance(server, text: str) -> tuple[tts.Utterance, float, float]:
    started = time.perf_counter()
    chunk = server.synthesize_chunk(text)
    synthesized = time.perf_counter()
    utterance = tts.join_chunks(text, "festival", [chunk])
    return utterance, synthesized - started, time.perf_counter() - synthesized


def one_sentence(asset: Asset, make_utterance, text: str, glb_path: Path) -> dict[str, float]:
    utterance, synthesis, phones = make_utterance(text)
    result = write_speech(asset, utterance, SpeechSyncOptions(text=text, add_face=True))
    started = time.perf_counter()
    export_gltf(asset.root_path, glb_path, ExportGltfOptions(validate=False, lods=False))
    glb = time.perf_counter() - started
    return {"synthesis": synthesis, "phones": phones, "curves": result.timings["curves"],
            "layer": result.timings["layer_write"], "glb": glb, "audio": utterance.duration, "frames": result.frames}


def measure(lengths, count: int, seed: int, engines) -> dict:
    results = {"machine": machine_details("usd-core", "pocketsphinx"), "lengths": list(lengths),
               "sentences_per_length": count, "seed": seed, "rows": [], "speech_sync_20_words": {}}
    with tempfile.TemporaryDirectory(prefix="vrz-bench-speech-sync-") as scratch:
        scratch = Path(scratch)
        imported = import_bvh(WALK, scratch, ImportBvhOptions(skin="smooth"))
        asset = Asset.open(imported.asset_path)
        glb_path = scratch / "said.glb"
        server = None
        makers = {"espeak": espeak_utterance}
        if "festival-server" in engines:
            started = time.perf_counter()
            server = tts_festival.FestivalServer().start()
            results["festival_server_start_seconds"] = time.perf_counter() - started
            makers["festival-server"] = lambda text: festival_utterance(server, text)
        try:
            for engine in engines:
                one_sentence(asset, makers[engine], "Warm up.", glb_path)
                for length in lengths:
                    samples = [one_sentence(asset, makers[engine], text, glb_path)
                               for text in sentences_for(length, count, seed)]
                    row = {"engine": engine, "words": length}
                    for key in (*STAGES, "audio", "frames"):
                        row[key] = statistics.fmean(sample[key] for sample in samples)
                    ends = [sum(sample[stage] for stage in STAGES[:4]) for sample in samples]
                    row["end_to_end"] = statistics.fmean(ends)
                    row["end_to_end_max"] = max(ends)
                    row["with_glb"] = row["end_to_end"] + row["glb"]
                    results["rows"].append(row)
                    print(f"  {engine:16s} {length:3d} words: {row['end_to_end'] * 1000:7.1f} ms"
                          f" (+ GLB {row['glb'] * 1000:6.1f} ms)", file=sys.stderr)
            asset.close()
            for engine in engines:
                engine_name = "espeak" if engine == "espeak" else "festival"
                # The command's Festival is the process-wide warm server: start it before timing.
                speech_sync(imported.asset_path, imported.asset_path,
                            SpeechSyncOptions(text="Warm up.", engine=engine_name, add_face=True))
                timings = []
                for text in sentences_for(20, count, seed + 1):
                    result = speech_sync(imported.asset_path, imported.asset_path,
                                         SpeechSyncOptions(text=text, engine=engine_name, add_face=True))
                    timings.append(dict(result.timings))
                results["speech_sync_20_words"][engine] = {
                    stage: statistics.fmean(entry[stage] for entry in timings) for stage in timings[0]
                }
        finally:
            if server is not None:
                server.stop()
            tts_festival.shutdown_warm_server()
    results["growth"] = growth(results["rows"], engines)
    return results


def growth(rows, engines) -> dict:
    """Least-squares ``end_to_end ≈ a + b · words`` and ``≈ c + d · audio seconds`` per engine."""
    fitted = {}
    for engine in engines:
        chosen = [row for row in rows if row["engine"] == engine]
        if len(chosen) < 2:
            continue
        words = np.array([row["words"] for row in chosen], dtype=np.float64)
        audio = np.array([row["audio"] for row in chosen], dtype=np.float64)
        totals = np.array([row["end_to_end"] for row in chosen], dtype=np.float64)
        per_word, fixed = np.polyfit(words, totals, 1)
        per_audio_second, fixed_audio = np.polyfit(audio, totals, 1)
        fitted[engine] = {"fixed_seconds": float(fixed), "seconds_per_word": float(per_word),
                          "fixed_seconds_audio_fit": float(fixed_audio),
                          "seconds_per_audio_second": float(per_audio_second)}
    return fitted


def markdown(results: dict) -> str:
    lines = [
        f"Speech-sync step, mean of {results['sentences_per_length']} random sentences per length"
        f" (seed {results['seed']}); milliseconds per sentence; the walk mannequin (31 joints, 120 fps) with the"
        f" generated head (1,682 vertices, 15 blend shapes).",
        "",
        "| engine | words | audio (s) | frames | synthesis | phones | curves | layer | **end to end** | max | GLB | with GLB |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for row in results["rows"]:
        lines.append(
            f"| {row['engine']} | {row['words']} | {row['audio']:.2f} | {row['frames']:.0f} | {row['synthesis'] * 1000:.1f}"
            f" | {row['phones'] * 1000:.2f} | {row['curves'] * 1000:.2f} | {row['layer'] * 1000:.1f}"
            f" | **{row['end_to_end'] * 1000:.1f}** | {row['end_to_end_max'] * 1000:.1f} | {row['glb'] * 1000:.1f}"
            f" | {row['with_glb'] * 1000:.1f} |"
        )
    twenty = [row for row in results["rows"] if row["words"] == 20]
    if twenty:
        lines += ["", "Average 20-word sentence, end to end:", ""]
        for row in twenty:
            goal = GOALS_SECONDS.get(row["engine"])
            verdict = "" if goal is None else f" (goal ≤ {goal} s: {'met' if row['end_to_end'] <= goal else 'missed'})"
            lines.append(f"* {row['engine']}: {row['end_to_end']:.3f} s{verdict}; with the GLB {row['with_glb']:.3f} s")
    if results.get("speech_sync_20_words"):
        lines += ["", "`speech_sync()` as the command runs it (asset opened from disk), 20 words, mean seconds:", ""]
        for engine, stages in results["speech_sync_20_words"].items():
            lines.append(f"* {engine}: " + ", ".join(f"{stage} {seconds:.4f}" for stage, seconds in stages.items()))
    if results.get("growth"):
        lines += ["", "Growth of the end-to-end time with length (least squares over the lengths):", ""]
        for engine, fit in results["growth"].items():
            lines.append(f"* {engine}: {fit['fixed_seconds'] * 1000:.1f} ms + {fit['seconds_per_word'] * 1000:.2f} ms per word"
                         f" ({fit['seconds_per_audio_second'] * 1000:.1f} ms per second of audio)")
    if "festival_server_start_seconds" in results:
        lines += ["", f"Festival server start: {results['festival_server_start_seconds']:.3f} s."]
    machine = results["machine"]
    lines += ["", f"Machine: {machine['cpu']}, {machine['usable_cpus']} usable CPUs, load {machine['load_average_at_start']},"
              f" Python {machine['python']}, numpy {machine['numpy']}, usd-core {machine['packages'].get('usd-core')}."]
    return "\n".join(lines)


def main(argv=None) -> int:
    arguments, lengths, engines = parse_arguments(argv, __doc__.split("\n\n")[0], ENGINES, ENGINES, 50)
    results = measure(lengths, arguments.sentences, arguments.seed, engines)
    print(json.dumps(results, indent=2) if arguments.json else markdown(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
