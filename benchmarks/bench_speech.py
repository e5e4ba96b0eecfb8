"""Speech pipeline benchmark: synthesis, phone timing and viseme curves per sentence length.

For each sentence length (words) it speaks ``--sentences`` random sentences
drawn (seeded) from a fixed word list with each engine: eSpeak NG in process,
Festival through the warm server, and Festival cold (one ``festival --batch``
per sentence). Stages, in milliseconds per sentence:

* ``synthesis``: the engine call (eSpeak: load, ``espeak_Synth``, unload;
  Festival: the request round trip, wave file read included);
* ``phones``: the phone timeline (eSpeak: events to phones and the stop-closure
  correction) and the :class:`~vrz_cli.speech.tts.Utterance`;
* ``visemes``: viseme segments, Cohen–Massaro curves at 60 fps and ARKit
  target curves.

Usage::

    python benchmarks/bench_speech.py                 # Markdown table
    python benchmarks/bench_speech.py --sentences 2   # quick run
    python benchmarks/bench_speech.py --json          # machine-readable
"""

from __future__ import annotations

import argparse
import json
import random
import statistics
import sys
import time

import numpy as np

from vrz_cli.speech import coarticulation
from vrz_cli.speech import tts
from vrz_cli.speech import espeak as tts_espeak
from vrz_cli.speech import festival as tts_festival
from vrz_cli.speech import visemes

WORDS = (
    "the a people time year way day man thing woman life child world school state family student group country"
    " problem hand part place case week company system program question work government number night point home"
    " water room mother area money story fact month lot right study book eye job word business issue side kind"
    " head house service friend father power hour game line end member law car city community name president team"
    " minute idea kid body information back parent face others level office door health person art war history"
    " party result change morning reason research girl guy moment air teacher force education good new first last"
    " long great little own other old big high different small large next early young important few public bad"
    " same able blue quick happy bright quiet simple strong clear warm cold green red black white open close"
    " bring carry find give keep leave make move play put run show speak take tell think turn walk want watch"
    " write build buy catch choose drive eat feel grow help learn listen meet pay read sing sit sleep stand"
    " swim travel visit wait wake win and but or because when while after before with without over under near"
    " beside through across behind between always never often maybe perhaps quickly slowly gently really very"
).split()

ARKIT_TARGETS = (
    "jawOpen", "mouthClose", "mouthFunnel", "mouthPucker", "mouthSmile_L", "mouthSmile_R", "mouthStretch_L",
    "mouthStretch_R", "mouthPress_L", "mouthPress_R", "mouthRollLower", "mouthRollUpper", "mouthLowerDown_L",
    "mouthLowerDown_R", "mouthUpperUp_L", "mouthUpperUp_R", "mouthShrugUpper", "tongueOut",
)

DEFAULT_LENGTHS = (1, 2, 5, 10, 15, 20, 25, 30)


def sentences_for(length: int, count: int, seed: int) -> list[str]:
    generator = random.Random(f"{seed}:{length}")
    result = []
    for _ in range(count):
        words = [generator.choice(WORDS) for _ in range(length)]
        words[0] = words[0].capitalize()
        result.append(" ".join(words) + ".")
    return result


def viseme_stage(utterance: tts.Utterance) -> np.ndarray:
    set_name, mapping, _ = visemes.viseme_mapping_for(ARKIT_TARGETS)
    curves = coarticulation.viseme_curves(utterance)
    return visemes.target_curves(curves.weights, mapping, ARKIT_TARGETS)


def run_espeak(text: str) -> dict[str, float]:
    started = time.perf_counter()
    with tts_espeak.EspeakSession() as session:
        samples, event_samples, event_symbols = session.synthesize_raw(text, tts_espeak.DEFAULT_VOICE)
        sample_rate = session.sample_rate
    synthesized = time.perf_counter()
    total_seconds = len(samples) / float(sample_rate)
    symbols, starts, ends = tts.contiguous_timeline(event_symbols, event_samples / float(sample_rate),
                                                    total_seconds, tts_espeak.PAUSE_SYMBOL)
    starts = tts_espeak.correct_stop_onsets(symbols, starts, samples, sample_rate,
                                            visemes.stop_mask(symbols, "espeak"))
    ends = np.append(starts[1:], total_seconds)
    chunk = tts.SynthesisChunk(symbols, starts, ends, samples, sample_rate, tts_espeak.DEFAULT_VOICE, "espeak")
    utterance = tts.join_chunks(text, "espeak", [chunk])
    timed = time.perf_counter()
    viseme_stage(utterance)
    done = time.perf_counter()
    return {"synthesis": synthesized - started, "phones": timed - synthesized, "visemes": done - timed,
            "audio": utterance.duration}


def run_festival(text: str, synthesize_chunk) -> dict[str, float]:
    started = time.perf_counter()
    chunk = synthesize_chunk(text)
    synthesized = time.perf_counter()
    utterance = tts.join_chunks(text, "festival", [chunk])
    timed = time.perf_counter()
    viseme_stage(utterance)
    done = time.perf_counter()
    return {"synthesis": synthesized - started, "phones": timed - synthesized, "visemes": done - timed,
            "audio": utterance.duration}


def measure(lengths, count: int, seed: int, engines) -> dict:
    results = {"lengths": list(lengths), "sentences_per_length": count, "seed": seed, "rows": []}
    server = None
    if "festival-server" in engines:
        started = time.perf_counter()
        server = tts_festival.FestivalServer().start()
        results["festival_server_start_seconds"] = time.perf_counter() - started
        server.synthesize_chunk("Warm up.")
    runners = {
        "espeak": run_espeak,
        "festival-server": (lambda text: run_festival(text, server.synthesize_chunk)) if server else None,
        "festival-batch": lambda text: run_festival(text, tts_festival.synthesize_chunk_batch),
    }
    run_espeak("Warm up.")
    try:
        for engine in engines:
            for length in lengths:
                samples = [runners[engine](text) for text in sentences_for(length, count, seed)]
                row = {"engine": engine, "words": length}
                for stage in ("synthesis", "phones", "visemes", "audio"):
                    row[stage] = statistics.fmean(sample[stage] for sample in samples)
                row["total"] = row["synthesis"] + row["phones"] + row["visemes"]
                row["real_time_factor"] = row["total"] / row["audio"] if row["audio"] else float("nan")
                results["rows"].append(row)
                print(f"  {engine:16s} {length:3d} words: {row['total'] * 1000:8.1f} ms", file=sys.stderr)
    finally:
        if server is not None:
            server.stop()
    return results


def markdown(results: dict) -> str:
    lines = [
        f"Speech pipeline, mean of {results['sentences_per_length']} random sentences per length"
        f" (seed {results['seed']}); milliseconds per sentence.",
        "",
        "| engine | words | synthesis | phones | visemes | total | audio (s) | × real time |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for row in results["rows"]:
        lines.append(
            f"| {row['engine']} | {row['words']} | {row['synthesis'] * 1000:.1f} | {row['phones'] * 1000:.2f}"
            f" | {row['visemes'] * 1000:.2f} | {row['total'] * 1000:.1f} | {row['audio']:.2f}"
            f" | {row['real_time_factor']:.4f} |"
        )
    goals = {"espeak": 0.38, "festival-server": 0.6, "festival-batch": None}
    twenty = [row for row in results["rows"] if row["words"] == 20]
    if twenty:
        lines += ["", "20-word sentence, end to end:", ""]
        for row in twenty:
            goal = goals.get(row["engine"])
            verdict = "" if goal is None else (f" (goal ≤ {goal} s: {'met' if row['total'] <= goal else 'missed'})")
            lines.append(f"* {row['engine']}: {row['total']:.3f} s{verdict}")
    if "festival_server_start_seconds" in results:
        lines += ["", f"Festival server start: {results['festival_server_start_seconds']:.3f} s."]
    return "\n".join(lines)


def parse_arguments(argv, description: str, engines: tuple[str, ...], default_engines: tuple[str, ...],
                    default_sentences: int):
    """Command line shared by the speech benchmarks: ``(arguments, lengths, engines)``."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--sentences", type=int, default=default_sentences,
                        help=f"random sentences per length (default {default_sentences})")
    parser.add_argument("--lengths", default=",".join(map(str, DEFAULT_LENGTHS)),
                        help="comma-separated sentence lengths in words, or a range like 1-30")
    parser.add_argument("--engines", default=",".join(default_engines), help=f"comma-separated: {', '.join(engines)}")
    parser.add_argument("--seed", type=int, default=2007)
    parser.add_argument("--json", action="store_true", help="print JSON instead of Markdown")
    arguments = parser.parse_args(argv)
    if arguments.sentences < 1:
        parser.error(f"--sentences must be at least 1, got {arguments.sentences!r}")
    if "-" in arguments.lengths:
        low, high = (int(part) for part in arguments.lengths.split("-"))
        lengths = list(range(low, high + 1))
    else:
        lengths = [int(part) for part in arguments.lengths.split(",") if part]
    if not lengths or min(lengths) < 1:
        parser.error(f"sentence lengths must be positive, got {arguments.lengths!r}")
    chosen = [name for name in arguments.engines.split(",") if name]
    unknown = sorted(set(chosen) - set(engines))
    if unknown:
        parser.error(f"unknown engines {unknown!r}")
    return arguments, lengths, chosen


def main(argv=None) -> int:
    engines = ("espeak", "festival-server", "festival-batch")
    arguments, lengths, engines = parse_arguments(argv, __doc__.split("\n\n")[0], engines, engines, 5)
    results = measure(lengths, arguments.sentences, arguments.seed, engines)
    print(json.dumps(results, indent=2) if arguments.json else markdown(results))
    return 0


if __name__ == "__main__":
    sys.exit(main())
