"""The live server of ``vrz serve``: HTTP + WebSocket streaming of avatars to the runtime page (one job).

:mod:`~vrz_cli.server.protocol` the wire format, :mod:`~vrz_cli.server.files`
what HTTP may send, :mod:`~vrz_cli.server.journal` the recording journal,
:mod:`~vrz_cli.server.avatars` the served assets, :mod:`~vrz_cli.server.app`
the asyncio server. The step is :mod:`vrz_cli.serve`.
"""
