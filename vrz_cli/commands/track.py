"""``vrz track``: whole-body tracking from orientation sensors, recorded (``vrz track STREAM``), simulated and live."""

from __future__ import annotations

from pathlib import Path

import click

from vrz_cli.cli import POSITIVE, _FiniteRange, _LibraryChoice, _Option, _options_default

_TRACK = "vrz_cli.track"
_LIVE = "vrz_cli.track_live"


def _track_default(name: str):
    return _options_default(_TRACK, "TrackOptions", name)


def _simulate_default(name: str):
    return _options_default(_TRACK, "SimulateOptions", name)


def _live_default(name: str):
    return _options_default(_LIVE, "LiveOptions", name)


class _TrackGroup(click.Group):
    """``vrz track STREAM …`` runs the ``stream`` subcommand; ``simulate`` and ``live`` are subcommands."""

    def parse_args(self, ctx, args):
        if args and args[0] not in self.commands and args[0] not in ("-h", "--help"):
            args = ["stream", *args]
        return super().parse_args(ctx, args)


@click.group("track", cls=_TrackGroup, context_settings={"help_option_names": ["-h", "--help"]})
def track_command() -> None:
    """Track an avatar from orientation sensors: vrz track STREAM --to ASSET --map MAP -o OUT (recorded),
    vrz track simulate (streams from mocap), vrz track live (VMC or DTrack over UDP)."""


def _method_options(function):
    """The tracker's flags, shared by the recorded and the live command."""
    options = [
        click.option("--recovery", cls=_Option, type=_LibraryChoice("vrz_cli.core.tracking", lambda m: m.RECOVERY_MODES),
                     default=_track_default("recovery"), show_default=True,
                     help="Catch-up after a drop-out: rho (the original's speed limit), damped (critically damped, "
                          "less lag) or none."),
        click.option("--raw", is_flag=True, help="The plain mapping: no τ test, no recovery (for comparison)."),
        click.option("--tau0", cls=_Option, type=POSITIVE, default=_track_default("tau0"), show_default=True,
                     help="τ₀, degrees: a sample farther than τ from the last accepted one is rejected."),
        click.option("--tau-rate", cls=_Option, type=_FiniteRange(min=0.0), default=_track_default("tau_rate"),
                     show_default=True, help="Δτ, degrees per second since the last accepted sample."),
        click.option("--rho", cls=_Option, type=POSITIVE, default=_track_default("rho"), show_default=True,
                     help="ρ, degrees per frame of catch-up in rho mode."),
        click.option("--recovery-time", cls=_Option, type=POSITIVE, default=_track_default("recovery_time"),
                     show_default=True, help="Time constant of the damped catch-up, seconds."),
        click.option("--reacquire", "reacquire_frames", cls=_Option, type=click.IntRange(min=0),
                     default=_track_default("reacquire_frames"), show_default=True,
                     help="Re-accept a sensor after this many consistent samples beyond τ (0: never)."),
        click.option("--offset-side", cls=_Option, type=_LibraryChoice("vrz_cli.core.tracking", lambda m: m.OFFSET_SIDES),
                     default=_track_default("offset_side"), show_default=True,
                     help="Where the per-sensor offset is exact: the sensor's reference frame (the original) or its mount."),
        click.option("--no-root-follow", "root_follows", flag_value=False, default=True,
                     help="Keep the skeleton root still instead of turning it with the pelvis sensor."),
        click.option("--no-legs", "fill_legs", flag_value=False, default=True,
                     help="Leave untracked legs in the dresspose instead of solving them by IK."),
        click.option("--pelvis-height", cls=_Option, type=_FiniteRange(0.5, 1.0), default=_track_default("pelvis_height"),
                     show_default=True, help="Root height for the leg IK, as a fraction of the dresspose's."),
    ]
    for option in reversed(options):
        function = option(function)
    return function


@track_command.command("stream")
@click.argument("stream", type=click.Path(exists=True, path_type=Path))
@click.option("--to", "asset", required=True, type=click.Path(exists=True, path_type=Path), help="Target asset (its skeleton).")
@click.option("--map", "sensor_map", required=True, type=click.Path(exists=True, path_type=Path),
              help="Sensor map, TOML (sensor id → H-Anim joint).")
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path), help="Output asset folder (a copy with the clip).")
@_method_options
@click.option("--max-gap", cls=_Option, type=POSITIVE, default=_track_default("max_gap"), show_default=True,
              help="Longest pause between frames accepted, seconds.")
@click.option("--name", cls=_Option, default=_track_default("name"), show_default=True, help="Name of the new clip.")
@click.option("--truth", type=click.Path(exists=True, path_type=Path),
              help="Ground truth file (default: STREAM's <stem>.truth.npz when present).")
@click.option("--report", is_flag=True, help="Also write track-report.json into the output asset.")
@click.option("--force", is_flag=True, help="Replace an existing output folder.")
def stream_command(stream, asset, sensor_map, output, truth, **values) -> None:
    """Track the recorded STREAM (CSV or JSON lines) onto the skeleton of --to; write a copy with the new clip."""
    from vrz_cli.track import TrackOptions, track_stream

    result = track_stream(stream, asset, sensor_map, output,
                          TrackOptions(truth=None if truth is None else str(truth), **values))
    for line in result.summary_lines():
        click.echo(line)


@track_command.command("simulate")
@click.argument("source", type=click.Path(exists=True, path_type=Path))
@click.option("--map", "sensor_map", required=True, type=click.Path(exists=True, path_type=Path), help="Sensor map, TOML.")
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path),
              help="Stream file to write (.csv or .jsonl); the ground truth goes beside it as <stem>.truth.npz.")
@click.option("--rate", cls=_Option, type=POSITIVE, default=_simulate_default("rate"), show_default=True,
              help="Sensor rate, Hz.")
@click.option("--seed", cls=_Option, type=int, default=_simulate_default("seed"), show_default=True, help="Random seed.")
@click.option("--noise", cls=_Option, type=_FiniteRange(min=0.0), default=_simulate_default("noise"), show_default=True,
              help="Orientation noise, degrees (standard deviation per axis).")
@click.option("--mounting", cls=_Option, type=_LibraryChoice("vrz_cli.core.tracking_sim", lambda m: m.MOUNTINGS),
              default=_simulate_default("mounting"), show_default=True,
              help="Side of the fixed random rotation per sensor: its reference frame or its mount on the bone.")
@click.option("--dropout-seconds", cls=_Option, type=POSITIVE, default=_simulate_default("dropout_seconds"),
              show_default=True, help="Mean length of a drop-out, seconds.")
@click.option("--lead-in", cls=_Option, type=_FiniteRange(min=0.0), default=_simulate_default("lead_in"),
              show_default=True, help="Seconds from the dresspose into the first frame.")
@click.option("--clean", is_flag=True, help="No noise, drop-outs or biased samples.")
@click.option("--convention", help="Joint naming preset of the BVH (default: detected).")
@click.option("--joint-map", type=click.Path(exists=True, path_type=Path), help="TOML joint mapping of the BVH to H-Anim.")
@click.option("--force", is_flag=True, help="Replace an existing stream and truth file.")
def simulate_command(source, sensor_map, output, joint_map, **values) -> None:
    """Simulate the sensors of --map on the BVH SOURCE: mounting rotations, noise, Markov drop-outs, biased samples."""
    from vrz_cli.track import SimulateOptions, simulate_stream

    result = simulate_stream(source, output, sensor_map,
                             SimulateOptions(joint_map=None if joint_map is None else str(joint_map), **values))
    for line in result.summary_lines():
        click.echo(line)


@track_command.command("live")
@click.option("--to", "asset", required=True, type=click.Path(exists=True, path_type=Path), help="Target asset (its skeleton).")
@click.option("--map", "sensor_map", required=True, type=click.Path(exists=True, path_type=Path), help="Sensor map, TOML.")
@click.option("--vmc", "vmc_port", type=click.IntRange(1, 65535), help="Receive VMC (OSC over UDP) on this port.")
@click.option("--dtrack", "dtrack_port", type=click.IntRange(1, 65535), help="Receive ART DTrack2 ASCII on this UDP port.")
@click.option("--bind", cls=_Option, default=_live_default("bind"), show_default=True, help="Address to listen on.")
@click.option("-o", "--output", required=True, type=click.Path(path_type=Path),
              help="Pose file to write (JSON lines, one pose per frame).")
@click.option("--send", cls=_Option, default=_live_default("send"), show_default=True,
              help="Send the poses over VMC to HOST:PORT ('' for no sending).")
@click.option("--rate", cls=_Option, type=POSITIVE, default=_live_default("rate"), show_default=True,
              help="Output frames per second.")
@click.option("--duration", type=POSITIVE, help="Stop after this many seconds (default: until interrupted).")
@click.option("--calibration-time", cls=_Option, type=POSITIVE, default=_live_default("calibration_time"),
              show_default=True, help="Seconds to wait for every sensor's first sample (the dresspose).")
@click.option("--record", type=click.Path(path_type=Path), help="Also record the incoming samples as a stream file.")
@click.option("--serve", metavar="URL", help="Drive an avatar of a running vrz serve: the URL it prints "
                                             "(http://HOST:PORT/#token=…).")
@click.option("--serve-token-file", type=click.Path(exists=True, dir_okay=False, path_type=Path),
              help="File holding the token of --serve (instead of the URL's #token=).")
@click.option("--avatar", help="Name of the served avatar to drive (default: the one showing --to, else the first).")
@_method_options
@click.option("--force", is_flag=True, help="Replace existing output files.")
def live_command(asset, sensor_map, vmc_port, dtrack_port, output, record, duration, serve, serve_token_file,
                 **values) -> None:
    """Drive the avatar of --to from live sensors; write the poses to -o, stream them out over VMC and, with
    --serve, into a running vrz serve as the controller of the avatar's motion."""
    from vrz_cli.track_live import LiveOptions, track_live

    token = None
    if serve_token_file is not None:
        if serve is None:
            raise click.UsageError("--serve-token-file needs --serve")
        token = serve_token_file.read_text(encoding="utf-8", errors="replace").strip()
    result = track_live(asset, sensor_map, output, LiveOptions(
        vmc_port=vmc_port, dtrack_port=dtrack_port, duration=duration,
        record=None if record is None else str(record), serve=serve, serve_token=token, **values))
    for line in result.summary_lines():
        click.echo(line)
