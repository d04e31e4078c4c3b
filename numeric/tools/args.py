"""The argument vocabulary shared by every ``sqk`` command.

One parser class and one set of argument types, so that the same option means and checks
the same thing in every command:

* :class:`Parser` -- an ``argparse.ArgumentParser`` that never matches abbreviated options
  (``allow_abbrev=False``), shows every default in ``--help`` and reports a usage error as
  one line on stderr (``sqk CMD: error: ...``) with exit status 2.
* :func:`real` -- one number in the safe grammar of :mod:`numeric.input.parse` (``pi/3``,
  ``1/sqrt(2)``), optionally inside an interval; :func:`real_list` -- a comma list of them
  (no empty items: ``1,,`` is rejected).
* :func:`integer` -- an integer written as a number of the same grammar (``5``, ``2**4``);
  ``5.5``, ``abc``, ``nan`` and code are rejected; optionally inside ``[lo, hi]``.
* :func:`dps` -- digits for mpmath, checked by :func:`numeric.input.precision.check_dps`
  (1 to ``MAX_DPS``).
* :func:`output_path` -- a file the command will write: checked when the arguments are
  read, before any work starts (the folder exists and is writable, the path is not a
  folder).
* :func:`guard` -- runs a command's ``main``: a ``ValueError`` of the library or an
  ``OSError`` becomes one line on stderr and a non-zero exit status; any other exception
  is a bug and keeps its traceback.
* :func:`progress_bar` -- a tqdm bar with elapsed time and ETA on stderr (or nothing).
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import textwrap

from numeric.input.parse import ExpressionError, parse_list, parse_number
from numeric.input.precision import MAX_DPS, check_dps

__all__ = ["Parser", "real", "real_list", "integer", "dps", "output_path", "add_quiet",
           "guard", "fail", "BadArgument", "CommandError", "progress_bar", "with_progress", "EXIT_USAGE",
           "EXIT_FAILED"]

#: exit status of a usage error or bad input
EXIT_USAGE = 2
#: exit status of a computation that ran and failed
EXIT_FAILED = 1


class BadArgument(argparse.ArgumentTypeError, ValueError):
    """A value the argument types refuse: argparse reports the message as it is, and code
    calling a type directly sees a ``ValueError``."""


class CommandError(ValueError):
    """Bad input found after parsing (e.g. a list whose length depends on ``--M``);
    ``code`` is the exit status."""

    def __init__(self, message, code=EXIT_USAGE):
        super().__init__(message)
        self.code = code


class _Formatter(argparse.ArgumentDefaultsHelpFormatter):
    """Paragraphs of the description wrapped one by one, the example lines of the epilog
    kept as written; defaults shown (unless the help text already says it, the default is
    ``None`` or the option is a flag)."""

    def _fill_text(self, text, width, indent):
        paras = []
        for para in text.split("\n\n"):
            if para.startswith("examples:"):
                paras.append("\n".join(indent + line for line in para.splitlines()))
            else:
                paras.append(textwrap.fill(" ".join(para.split()), width,
                                           initial_indent=indent, subsequent_indent=indent))
        return "\n\n".join(paras)

    def _get_help_string(self, action):
        text = action.help or ""
        if "default" in text or action.default in (None, False, argparse.SUPPRESS) \
                or action.required:
            return text
        return super()._get_help_string(action)


class Parser(argparse.ArgumentParser):
    """The ``sqk`` argument parser: no abbreviations, defaults in ``--help``, one-line errors."""

    def __init__(self, prog, description, examples=(), **kw):
        epilog = None
        if examples:
            epilog = "examples:\n" + "\n".join(f"  {e}" for e in examples)
        kw.setdefault("formatter_class", _Formatter)
        super().__init__(prog=prog, description=description, epilog=epilog,
                         allow_abbrev=False, **kw)

    def error(self, message):
        self.exit(EXIT_USAGE, f"{self.prog}: error: {_one_line(message)}\n")


def _one_line(text):
    return " ".join(str(text).split())


def _show(text):
    text = str(text)
    return repr(text if len(text) <= 60 else text[:57] + "...")


def real(lo=None, hi=None, lo_open=False, hi_open=False, what="a number"):
    """Argument type: one number of the safe grammar, inside the given interval (``None``:
    unbounded; the ``*_open`` flags exclude the end).  Always finite."""
    interval = _interval(lo, hi, lo_open, hi_open)

    def convert(text):
        try:
            v = parse_number(text)
        except ExpressionError as exc:
            raise BadArgument(_one_line(exc)) from None
        _check_range(v, lo, hi, lo_open, hi_open, text, what, interval)
        return v

    convert.__name__ = "number"
    return convert


def real_list(lo=None, hi=None, lo_open=False, hi_open=False, what="numbers"):
    """Argument type: a comma list of numbers of the safe grammar, each inside the interval;
    empty items (``1,,``, ``,``) are rejected."""
    interval = _interval(lo, hi, lo_open, hi_open)

    def convert(text):
        items = str(text).split(",")
        if any(not item.strip() for item in items):
            raise BadArgument(
                f"expected a comma list of numbers without empty items, got {_show(text)}")
        try:
            vals = parse_list(text)
        except ExpressionError as exc:
            raise BadArgument(_one_line(exc)) from None
        for item, v in zip(items, vals):
            _check_range(v, lo, hi, lo_open, hi_open, item.strip(), what, interval)
        return vals

    convert.__name__ = "list"
    return convert


def integer(lo=None, hi=None, what="an integer"):
    """Argument type: an integer written in the safe grammar (``5``, ``2**4``), in
    ``[lo, hi]``; non-integers (``5.5``), non-numbers and code are rejected."""
    interval = _interval(lo, hi, False, False)

    def convert(text):
        try:
            v = parse_number(text)
        except ExpressionError as exc:
            raise BadArgument(_one_line(exc)) from None
        if v != math.floor(v) or abs(v) >= 2.0 ** 53:
            raise BadArgument(f"expected {what}, got {_show(text)}")
        n = int(v)
        if (lo is not None and n < lo) or (hi is not None and n > hi):
            raise BadArgument(f"expected {what} in {interval}, got {n}")
        return n

    convert.__name__ = "integer"
    return convert


def dps(text):
    """Argument type: mpmath digits, an integer from 1 to ``MAX_DPS`` (the user's request;
    guard digits beyond it are added inside the library)."""
    n = integer(1, MAX_DPS, what="a number of digits")(text)
    try:
        return check_dps(n)
    except ValueError as exc:  # the library's own rule, should it be narrower
        raise BadArgument(_one_line(exc)) from None


def _interval(lo, hi, lo_open, hi_open):
    left = "(-inf" if lo is None else ("(" if lo_open else "[") + f"{lo:g}"
    right = "inf)" if hi is None else f"{hi:g}" + (")" if hi_open else "]")
    return f"{left}, {right}"


def _check_range(v, lo, hi, lo_open, hi_open, text, what, interval):
    bad = (lo is not None and (v < lo or (lo_open and v == lo))) or \
          (hi is not None and (v > hi or (hi_open and v == hi)))
    if bad:
        raise BadArgument(f"expected {what} in {interval}, got {_show(text)} "
                                         f"= {v:.17g}")


def output_path(text):
    """Argument type: a file the command will write.  The folder must exist and be writable
    and the path must not be a folder; checked before any work is done."""
    path = str(text)
    if not path.strip():
        raise BadArgument("expected a file name, got an empty text")
    if "\0" in path:
        raise BadArgument(f"invalid file name {_show(path)}")
    if os.path.isdir(path):
        raise BadArgument(f"{path!r} is a folder, expected a file name")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise BadArgument(f"cannot write {path!r}: the folder {folder!r} "
                                         f"does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise BadArgument(f"cannot write {path!r}: the folder {folder!r} "
                                         f"is not writable")
    if os.path.exists(path) and not os.access(path, os.W_OK):
        raise BadArgument(f"cannot write {path!r}: the file is not writable")
    return path


def add_quiet(parser):
    """``--quiet`` (alias ``--no-progress``): no progress bar on stderr."""
    parser.add_argument("--quiet", "--no-progress", dest="quiet", action="store_true",
                        help="no progress bar on stderr (stdout carries the results only)")


def fail(prog, message, code=EXIT_USAGE):
    """Print ``prog: error: message`` as one line on stderr; return ``code``."""
    print(f"{prog}: error: {_one_line(message)}", file=sys.stderr)
    return code


#: library errors that report a failed computation rather than bad input (exit status 1)
_FAILED_COMPUTATION = ("ConvergenceError", "DesignError")


def guard(prog, fn, *args, **kw):
    """Run ``fn(*args, **kw)`` (a command's ``main``) and return its exit status.

    ``CommandError`` -> its code; any other ``ValueError`` of the library -> 2 (bad input)
    unless it reports a computation that ran and failed (``ConvergenceError``,
    ``DesignError``: -> 1); ``OSError`` (the disk refused a file) -> 1;
    ``KeyboardInterrupt`` -> 130.  All as one line on stderr.  Other exceptions are bugs
    and propagate with their traceback.
    """
    try:
        code = fn(*args, **kw)
    except CommandError as exc:
        return fail(prog, exc, exc.code)
    except ValueError as exc:
        failed = type(exc).__name__ in _FAILED_COMPUTATION
        return fail(prog, exc, EXIT_FAILED if failed else EXIT_USAGE)
    except RuntimeError as exc:
        if type(exc).__name__ in _FAILED_COMPUTATION:  # the computation ran and did not converge
            return fail(prog, f"did not converge: {exc}", EXIT_FAILED)
        raise
    except BrokenPipeError:  # stdout closed by the reader (sqk ... | head): stop quietly
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError):
            pass
        return EXIT_FAILED
    except OSError as exc:
        return fail(prog, f"{exc.strerror or exc}"
                    + (f": {exc.filename!r}" if exc.filename else ""), EXIT_FAILED)
    except KeyboardInterrupt:
        return fail(prog, "interrupted", 130)
    return 0 if code is None else int(code)


def with_progress(fn, *args, progress, **kw):
    """``fn(*args, progress=progress, **kw)`` if ``fn`` takes a ``progress`` argument, else
    ``fn(*args, **kw)`` (library versions without one)."""
    import inspect

    try:
        params = inspect.signature(fn).parameters
    except (TypeError, ValueError):  # pragma: no cover - builtins
        params = {}
    if "progress" in params:
        return fn(*args, progress=progress, **kw)
    return fn(*args, **kw)


def progress_bar(total, desc, quiet=False, unit="it", counts=True):
    """A tqdm bar on stderr with elapsed time and ETA (appears after 0.5 s), or ``None``
    when ``quiet``.  ``counts=False`` shows the percentage only (a continuous total)."""
    if quiet:
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover - tqdm is a declared dependency
        return None
    middle = " {n_fmt}/{total_fmt}" if counts else ""
    return tqdm(total=total, desc=desc, file=sys.stderr, leave=False, delay=0.5, unit=unit,
                bar_format="{l_bar}{bar}|" + middle + " [{elapsed}<{remaining}]{postfix}")
