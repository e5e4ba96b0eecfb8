"""``vrz ``: click adapters (flags to options, one library call, summary lines)."""

from __future__ import annotations

from pathlib import Path

import click

from vrz_cli.cli import _Option, _LibraryChoice, _options_default, _coarticulation_default


@click.command("speech-sync")
@click.argument("asset", type=click.Path(exists=True, path_type=Path))
@click.option("--text", help="What the character says.")
@click.option("--text-file", type=click.Path(exists=True, dir_okay=False, path_type=Path), help="UTF-8 file with the text.")
# The engine list is read when first needed, so engines registered before then are offered too.
@click.option("--engine", cls=_Option, type=_LibraryChoice("vrz_cli.speech.engines", lambda engines: engines.available_engines()),
              default=_options_default("vrz_cli.speech_sync", "SpeechSyncOptions", "engine"), show_default=True,
              help="eSpeak NG in process, Festival's warm server, or a cold Festival per sentence.")
@click.option("--voice", help="Engine voice (default: US English).")
@click.option("--emotion", help="Blend an emotion in: happy, sad, angry, surprised or relaxed.")
@click.option("--audio", type=click.Path(dir_okay=False, path_type=Path), help="Align this WAV recording of the text instead of synthesising.")
@click.option("--add-face", is_flag=True, help="Generate a parametric head with viseme blend shapes on the head joint.")
# speech-sync's library checks these values itself (UsageError, exit 2) with messages naming them.
@click.option("--fps", type=float, help="Weight samples per second (default: the asset's frame rate).")
@click.option("--lead-ms", cls=_Option, type=float, default=_coarticulation_default("visual_lead_seconds", 1000.0),
              show_default=True, help="Visual lead over the audio, 0-40 ms.")
@click.option("--audio-latency", cls=_Option, type=float, default=_coarticulation_default("audio_latency_seconds"),
              show_default=True, help="Audio device/network latency, seconds.")
@click.option("--video-latency", cls=_Option, type=float, default=_coarticulation_default("video_latency_seconds"),
              show_default=True, help="Video device/network latency, seconds.")
@click.option("--listener-distance", cls=_Option, type=float, default=_coarticulation_default("listener_distance_m"),
              show_default=True, help="Listener distance, metres (343 m/s).")
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path), help="Output asset folder (the asset itself: in place).")
@click.option("--max-characters", cls=_Option, type=click.IntRange(min=1),
              default=_options_default("vrz_cli.speech_sync", "SpeechSyncOptions", "max_characters"), show_default=True,
              help="Longest text spoken in one run (about 1,000 characters a minute).")
@click.option("--force", is_flag=True, help="Replace an existing output folder.")
def speech_sync_command(asset, text, text_file, engine, voice, emotion, audio, add_face, fps, lead_ms, audio_latency,
                        video_latency, listener_distance, output, max_characters, force) -> None:
    """Make an asset speak: audio, phones and lip-sync blend-shape weights in its speech layer."""
    from vrz_cli.speech.coarticulation import MAX_VISUAL_LEAD_SECONDS, CoarticulationOptions
    from vrz_cli.errors import UsageError
    from vrz_cli.speech_sync import SpeechSyncOptions, read_text_file, speech_sync

    if (text is None) == (text_file is None):
        raise UsageError("give --text or --text-file (one of them)")
    if not 0.0 <= lead_ms <= MAX_VISUAL_LEAD_SECONDS * 1000.0:
        raise UsageError(f"--lead-ms must be between 0 and {MAX_VISUAL_LEAD_SECONDS * 1000.0:g}, got {lead_ms!r}")
    options = SpeechSyncOptions(
        text=text if text is not None else read_text_file(text_file, max_characters),
        max_characters=max_characters,
        engine=engine,
        voice=voice,
        audio=audio,
        emotion=emotion,
        add_face=add_face,
        frames_per_second=fps,
        coarticulation=CoarticulationOptions(
            visual_lead_seconds=lead_ms / 1000.0,
            audio_latency_seconds=audio_latency,
            video_latency_seconds=video_latency,
            listener_distance_m=listener_distance,
        ),
        force=force,
    )
    result = speech_sync(asset, output, options)
    for line in result.summary_lines():
        click.echo(line)
