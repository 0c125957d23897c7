"""The touchdown command line: each command parses, calls one library function, and formats."""

from __future__ import annotations

import importlib
import sys
import traceback
import warnings

import typer
from astropy.units import UnitsError
from typer.exceptions import TyperException

from .. import __version__
from ..exceptions import QuantityFormatError, TouchdownError

app = typer.Typer(
    name="touchdown",
    help="Planetary touchdown mission support: predict probe penetration into regolith from the hierarchical "
    "granular drag model (Okubo & Katsuragi 2022).",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # help texts are plain: '[unit]' in 'time [unit]' is text, not markup
)

_state = {"debug": False}


def _version(value: bool):
    if value:
        typer.echo(f"touchdown {__version__}")
        raise typer.Exit()


@app.callback()
def root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version and exit."
    ),
    debug: bool = typer.Option(False, "--debug", help="Show tracebacks of errors."),
):
    """touchdown: planetary touchdown mission support."""
    _state["debug"] = debug


#: The commands, each defined in the module of its name, which attaches it to `app` when imported.
COMMANDS = ("predict", "simulate", "invert", "trade", "catalog", "calibrate", "reproduce", "bench")


def _register(argv: list[str]) -> None:
    """Import the module of the command named on the command line, or every command module when none is named (to
    list them in the help or the usage error), or none for a bare --version: a command then starts up with its own
    imports only, not those of every other command (bench alone pulls in a second of them)."""
    named = next((arg for arg in argv if not arg.startswith("-")), None)
    if named is None and "--version" in argv:
        return
    for name in (named,) if named in COMMANDS else COMMANDS:
        importlib.import_module(f".{name}", __package__)


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; return the exit code (0 success, 2 usage error, 1 data or physics error)."""
    argv = list(sys.argv[1:] if argv is None else argv)
    _register(argv)
    _state["debug"] = "--debug" in argv
    command = typer.main.get_command(app)
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # results carry their warnings; the commands print them
            code = command.main(args=argv, prog_name="touchdown", standalone_mode=False)
    except typer.Exit as exc:
        return exc.exit_code
    except typer.Abort:
        typer.echo("aborted", err=True)
        return 1
    except (TyperException, QuantityFormatError, UnitsError) as exc:  # typer's usage errors derive from TyperException
        if _state["debug"]:
            traceback.print_exc()
        message = exc.format_message() if hasattr(exc, "format_message") else str(exc)
        typer.echo(f"touchdown: usage error: {message}", err=True)
        return 2
    except (TouchdownError, OSError) as exc:  # the project's own errors, and the file system's; a bug is a traceback
        if _state["debug"]:
            traceback.print_exc()
        typer.echo(f"touchdown: error: {exc}", err=True)
        return 1
    return code if isinstance(code, int) else 0


def run() -> None:  # console-script entry point
    sys.exit(main())
