"""Helpers shared by the test modules: independent glTF loaders and validators."""
