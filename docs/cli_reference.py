"""The command-line reference, generated at build time from the commands themselves (so that it cannot drift from
them): every command and subcommand of the ``touchdown`` Typer app, its help, and each argument and option as
``touchdown COMMAND --help`` prints it (its flags, its type, its help and default), written as a MyST page into
docs/generated (not kept in git)."""

from pathlib import Path


def _cell(text) -> str:
    return " ".join(str(text).split()).replace("|", "\\|")


def _command(name: str, command, level: int) -> list[str]:
    ctx = command.make_context(name, [], resilient_parsing=True)
    lines = [f"{'#' * level} `{name}`", "", " ".join((command.help or "").split()), ""]
    rows = []
    for param in command.params:
        record = param.get_help_record(ctx)  # what --help prints; None for an argument
        if param.param_type_name == "argument":
            rows.append((f"`{param.name.upper()}`", "argument" + (", repeatable" if param.nargs == -1 else "")))
        elif record is not None and not record[0].startswith("--help"):
            rows.append((f"`{record[0]}`", record[1]))
    if rows:
        lines += ["| argument or option | what it does |", "|---|---|", *(f"| {_cell(a)} | {_cell(b)} |" for a, b in rows), ""]
    for sub, child in sorted(getattr(command, "commands", {}).items()):  # a group: its subcommands
        lines += _command(f"{name} {sub}", child, min(level + 1, 4))
    return lines


def write(path: Path) -> Path:
    """Write the reference of every command to ``path`` (a .md file) and return it."""
    import importlib

    import typer.main

    from touchdown.cli.app import COMMANDS, app

    for name in COMMANDS:  # each command registers itself when its module is imported (the CLI starts up lazily)
        importlib.import_module(f"touchdown.cli.{name}")
    root = typer.main.get_command(app)
    lines = ["# Command-line reference", "",
             "Generated from the commands at build time: every argument and option as `touchdown COMMAND --help` "
             "prints it. How to use each, with examples, is in the [user guide](../usage.md).", ""]
    for name, command in sorted(root.commands.items()):
        lines += _command(f"touchdown {name}", command, 2)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path
