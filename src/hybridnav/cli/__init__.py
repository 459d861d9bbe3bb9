"""The ``hybridnav`` command line: ``run``, ``reproduce``, ``check``, ``list``, ``info``,
``schema``, ``campaign``, ``sim``, one module each in this package.

Exit statuses (INTERFACE.md): 0 every run reached the target without collision; 1 the
scenario ran and some run did not; 2 the input or the call was invalid, with a one-line
message ``hybridnav: error: <file>: <key>: <rule>`` on standard error and no traceback.
Only invalid input (:class:`~hybridnav.errors.HybridnavError`, unreadable files) is
turned into status 2; any other exception is a bug and propagates.

With ``--json`` standard output holds exactly one JSON object; progress bars, logs and
the list of written files go to standard error.
"""

from __future__ import annotations

import argparse
import logging
import sys
from collections.abc import Callable

from hybridnav import __version__
from hybridnav.cli import campaign, check, info, listing, reproduce, run, schema, sim
from hybridnav.cli._common import (
    EXIT_FAILED_RUN,
    EXIT_INVALID,
    EXIT_OK,
    PROG,
    _error,
    _silence_stdout,
)
from hybridnav.errors import HybridnavError

__all__ = ["EXIT_FAILED_RUN", "EXIT_INVALID", "EXIT_OK", "PROG", "build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``hybridnav`` and its subcommands."""
    parser = argparse.ArgumentParser(
        prog=PROG,
        description="Hybrid feedback robot navigation (the controllers of the thesis "
        "'Hybrid feedback for autonomous navigation').",
        epilog="Exit status: 0 every run reached the target without collision; 1 it ran "
        "and some run did not; 2 the input or the call was invalid.",
    )
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    parser.add_argument(
        "-v", "--verbose", action="count", default=0, help="log more (on standard error)"
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    scen_help = "a scenario file (YAML) or the name of a shipped scenario (see: hybridnav list)"
    run.add_parser(sub, scen_help)
    reproduce.add_parser(sub, scen_help)
    check.add_parser(sub, scen_help)
    listing.add_parser(sub, scen_help)
    info.add_parser(sub, scen_help)
    schema.add_parser(sub, scen_help)
    campaign.add_parser(sub, scen_help)
    sim.add_parser(sub, scen_help)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run ``hybridnav`` with ``argv`` (default: ``sys.argv[1:]``); returns the exit status."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version, or a usage error (argparse printed it)
        code = e.code
        return code if isinstance(code, int) else (EXIT_OK if code is None else EXIT_INVALID)
    if args.verbose:
        logging.basicConfig(
            level=logging.DEBUG if args.verbose > 1 else logging.INFO,
            stream=sys.stderr,
            format="%(name)s: %(message)s",
        )
    func: Callable[[argparse.Namespace], int] | None = getattr(args, "func", None)
    if func is None:
        parser.print_help(sys.stderr)
        return EXIT_INVALID
    try:
        return func(args)
    except BrokenPipeError:  # check/list output cut short by the reader (| head)
        _silence_stdout()
        return EXIT_OK
    except HybridnavError as e:
        return _error(str(e))
    except OSError as e:  # e.g. --out into a place that cannot be written
        where = f"{e.filename}: " if e.filename else ""
        return _error(f"{where}{e.strerror or e}")
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
