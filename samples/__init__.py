"""The samples ``vrz demo`` runs on, shipped as package data (``vrz_cli.samples``); attribution in SOURCES.md."""
