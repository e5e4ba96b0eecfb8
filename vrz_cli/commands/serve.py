"""``vrz serve``: stream assets live to the vrz runtime page."""

from __future__ import annotations

from pathlib import Path

import click

from vrz_cli.cli import _Option, _options_default

_SERVE = "vrz_cli.serve"


def _default(name: str):
    return _options_default(_SERVE, "ServeOptions", name)


@click.command("serve")
@click.argument("assets", nargs=-1, required=True, type=click.Path(exists=True, path_type=Path))
@click.option("--host", cls=_Option, default=_default("host"), show_default=True,
              help="Address to listen on (anything but loopback is reachable from other machines).")
@click.option("--port", cls=_Option, type=click.IntRange(0, 65535), default=_default("port"), show_default=True,
              help="Port for HTTP and WebSocket (0: any free port).")
@click.option("--token-file", type=click.Path(exists=True, dir_okay=False, path_type=Path),
              help="File holding the access token (default: a random one per run).")
@click.option("--record", is_flag=True, help="Keep what remote motion controllers send; write it as a clip on stop.")
@click.option("--vmc", metavar="HOST:PORT", help="Also send avatar 0 as VMC (OSC over UDP) to this receiver.")
@click.option("--graph", type=click.Path(exists=True, path_type=Path), help="Motion graph asset for walk-to.")
@click.option("--cache", type=click.Path(file_okay=False, path_type=Path),
              help="Folder for the GLB exports (default: $XDG_CACHE_HOME/vrz/serve).")
@click.option("--runtime", type=click.Path(exists=True, file_okay=False, path_type=Path),
              help="Folder of the runtime page (default: the one installed with vrz).")
@click.option("--max-clients", cls=_Option, type=click.IntRange(min=1), default=_default("max_clients"),
              show_default=True, help="Connections at once.")
def serve_command(assets, **values) -> None:
    """Serve ASSETS to the vrz runtime page: prints the URL to open; Ctrl-C stops."""
    from vrz_cli.serve import ServeOptions, serve

    def announce(url: str) -> None:
        click.echo(f"vrz serve: {url}  (Ctrl-C stops; layers written atomically on stop)")

    result = serve(list(assets), ServeOptions(**values), announce=announce)
    for line in result.summary_lines():
        click.echo(line)
