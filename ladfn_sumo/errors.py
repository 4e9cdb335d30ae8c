"""Errors a user can fix: each carries one sentence naming the file (or value) and the fix.

The CLI and tools print ``str(error)`` and exit with status 2 instead of a traceback.
"""

from __future__ import annotations

from pathlib import Path


class LadfnError(Exception):
    """Base of every error caused by user input (files, config values, scenarios)."""


class ScenarioError(LadfnError):
    """A scenario file is missing, malformed or lacks what the loop needs."""

    def __init__(self, path: str | Path, problem: str) -> None:
        super().__init__(f"{path}: {problem}")
        self.path = Path(path)


class ConfigError(LadfnError):
    """A configuration value is out of range or misspelled."""
