"""Errors a user can fix: each carries one sentence naming the file (or value) and the fix.

The CLI and every tool print ``error: <sentence>`` and exit with status 2 instead of a
traceback (``fail``); Ctrl-C or SIGTERM ends them with one line and status 130
(``interruptible``), having written nothing half-way.
"""

from __future__ import annotations

import os
import signal
import sys
from contextlib import contextmanager
from pathlib import Path
from typing import NoReturn

EXIT_BAD_INPUT = 2
EXIT_INTERRUPTED = 130  # 128 + SIGINT, what a shell reports for Ctrl-C
EXIT_BROKEN_PIPE = 141  # 128 + SIGPIPE, what a shell reports for a writer whose reader went away


class LadfnError(Exception):
    """Base of every error caused by user input (files, config values, scenarios)."""


class ScenarioError(LadfnError):
    """A scenario file is missing, malformed or lacks what the loop needs."""

    def __init__(self, path: str | Path, problem: str) -> None:
        super().__init__(f"{path}: {problem}")
        self.path = Path(path)


class ConfigError(LadfnError):
    """A configuration value is out of range or misspelled."""


class OutputError(LadfnError):
    """A results folder cannot be written, or holds a finished run that would be replaced."""


def fail(message: str) -> NoReturn:
    """One line on stderr, exit status 2: the convention for bad input across the CLI and tools."""
    print(f"error: {message}", file=sys.stderr)
    sys.exit(EXIT_BAD_INPUT)


def broken_pipe() -> NoReturn:
    """The reader of our output went away (``| head -1``): end as SIGPIPE ends a Unix tool,
    silently with status 141, stdout pointed at /dev/null so that the exit's flush raises
    nothing more. What was written before stays; what was being written unwinds as for Ctrl-C."""
    os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
    sys.exit(EXIT_BROKEN_PIPE)


def interruptible() -> None:
    """Make SIGTERM behave as Ctrl-C (a KeyboardInterrupt), so that both unwind through the
    same ``finally`` blocks: staging folders removed, SUMO closed. Ctrl-C raises even where
    the shell started us with SIGINT ignored (a background job)."""
    global _signalled
    _signalled = False  # a fresh start: an earlier command in this process may have been interrupted
    signal.signal(signal.SIGTERM, _interrupt)
    signal.signal(signal.SIGINT, _interrupt)


def check_interrupt() -> None:
    """Raise the KeyboardInterrupt of a signal that came and was swallowed on its way: some
    libraries catch BaseException around their optional imports (trimesh, 144 times), so a
    Ctrl-C that lands there would else be lost and the run go on. The loop calls this a tick."""
    if _signalled:
        raise KeyboardInterrupt


@contextmanager
def held_signals():
    """Ctrl-C and SIGTERM held back until the block ends (then delivered): around what must not
    be cut half-way — a folder's commit, and the imports of torch and open3d, whose
    initialisation, cut by the signal, leaves the interpreter unable to exit with its status
    (1, or death by SIGINT, after the one-line message: 4 of 58 SIGTERMs 8 s into a run
    under load, the run's CLI)."""
    global _holding
    held = {signal.SIGINT, signal.SIGTERM}
    signal.pthread_sigmask(signal.SIG_BLOCK, held)  # one that comes now waits in the kernel ...
    _holding += 1  # ... and one that came just before, whose handler runs only now, waits here
    try:
        yield
    finally:
        _holding -= 1
        signal.pthread_sigmask(signal.SIG_UNBLOCK, held)
    if _signalled and not _holding:
        raise KeyboardInterrupt


def caused_by_interrupt(error: BaseException) -> bool:
    """Whether Ctrl-C or SIGTERM is behind ``error``: a signal that lands inside compiled
    code (a numba dispatcher loading its cache) comes out as a SystemError caused by it."""
    while error is not None:
        if isinstance(error, KeyboardInterrupt):
            return True
        error = error.__cause__ or error.__context__
    return False


def interrupted(what: str) -> NoReturn:
    print(f"interrupted: {what}", file=sys.stderr)
    _forget_unhandled_interrupt()
    sys.exit(EXIT_INTERRUPTED)


def _forget_unhandled_interrupt() -> None:
    """CPython latches a process-wide flag (``_Py_UnhandledKeyboardInterrupt``) whenever a
    KeyboardInterrupt leaves code run by exec() or eval() of a string, and never clears it
    when that interrupt is caught further up; at exit, with the flag set, the interpreter
    kills itself with SIGINT whatever status sys.exit gave. numpy's and the standard
    library's imports build functions that way, so a Ctrl-C or SIGTERM that lands in an
    import ended a run as death by SIGINT (-2) after its one-line message: measured, the
    flag read 0 in the handler and 1 here in every such run. We caught the interrupt, so
    it is handled: clear the flag. An interpreter without the symbol keeps its own rule."""
    import ctypes

    try:
        ctypes.c_int.in_dll(ctypes.pythonapi, "_Py_UnhandledKeyboardInterrupt").value = 0
    except (AttributeError, ValueError):  # not exported by this interpreter (3.12 keeps it in _PyRuntime)
        pass


_signalled = False  # a SIGINT or SIGTERM has come (interruptible's handlers)
_holding = 0  # how many held_signals blocks are open


def _interrupt(signum, frame) -> None:
    global _signalled
    _signalled = True
    if not _holding:
        raise KeyboardInterrupt


def check_numbers(args, **rules: tuple[str, float]) -> None:
    """Before anything runs: each flag's value (``dest=(">=" or ">", bound)``; a list: each of
    its values) within its bound, else one line naming the flag and exit status 2. A flag left
    at None is not checked."""
    for dest, (op, bound) in rules.items():
        value = getattr(args, dest, None)
        for item in value if isinstance(value, (list, tuple)) else [value]:
            if item is None:
                continue
            if (op == ">=" and not item >= bound) or (op == ">" and not item > bound):
                need = f"{bound:g} or more" if op == ">=" else f"more than {bound:g}"
                fail(f"--{dest.replace('_', '-')} {item:g}: give {need}")
