"""The click adapters of every ``vrz`` command, one module per command (or family), loaded lazily by :mod:`vrz_cli.cli`.

Each module defines one ``click.Command`` and imports only click and
:mod:`vrz_cli.cli` (for the shared option types) at import time; the step it
runs is imported inside the command. Register it in ``vrz_cli.cli.LAZY_COMMANDS``.
"""
