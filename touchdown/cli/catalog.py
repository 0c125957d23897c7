"""`touchdown catalog list|show|validate`."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Annotated

import astropy.units as u
import typer
from rich.console import Console
from rich.table import Table

from ..api._catalog import (
    KINDS,
    LISTED,
    REFERENCES,
    catalog_entries,
    catalog_entry,
    jsonable,
    reference_table,
    validate_catalog,
)
from .app import app

catalog_app = typer.Typer(help="List, show and validate the regolith, body and probe catalogues.", no_args_is_help=True)
app.add_typer(catalog_app, name="catalog")

CatalogOption = Annotated[
    list[Path] | None, typer.Option("--catalog", help="Extra ECSV catalogue adding or overriding entries (repeatable).")
]


def _cell(value) -> str:
    if isinstance(value, u.Quantity):
        return "" if value.value != value.value else f"{value.value:.4g} {value.unit:s}".strip()
    return "" if value is None else str(value)


@catalog_app.command("list")
def list_command(
    kind: Annotated[
        str | None,
        typer.Argument(
            help="regolith, bodies or probes (default: all three); or the reference tables evidence (low-gravity "
            "studies), touchdowns (real contacts), restitution (measured rebounds), dem_series and "
            "dem_series_s850c01h (the project's discrete-element gravity series) and dem_traces and "
            "dem_traces_s850c01h (their probes' traces)."
        ),
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
    as_csv: Annotated[bool, typer.Option("--csv", help="Print CSV.")] = False,
    catalog: CatalogOption = None,
):
    """List catalogue entries with their key values; assumed and placeholder values are flagged."""
    if kind in REFERENCES:
        _list_reference(kind, as_json, as_csv)
        return
    if kind is not None and kind not in KINDS:
        raise typer.BadParameter(f"'{kind}' is not one of {', '.join((*KINDS, *REFERENCES))}", param_hint="KIND")
    rows = catalog_entries(kind, catalogs=catalog or [])
    if as_json:
        typer.echo(
            json.dumps({k: [{c: jsonable(v) for c, v in r.items()} for r in rs] for k, rs in rows.items()}, indent=2)
        )
        return
    if as_csv:
        buffer = io.StringIO()
        for k, rs in rows.items():
            # a column's unit from any entry that has the value (the first may lack it: a lab sphere has no speed)
            units = {c: next((r[c].unit for r in rs if isinstance(r[c], u.Quantity)), None) for c in rs[0]}
            header = ["kind"] + [c if unit is None else f"{c} [{unit:s}]" for c, unit in units.items()]
            writer = csv.writer(buffer)
            writer.writerow(header)
            for r in rs:
                writer.writerow(
                    [k] + [v.to_value(units[c]) if isinstance(v, u.Quantity) else ("" if v is None else v)
                           for c, v in r.items()]
                )
        typer.echo(buffer.getvalue().rstrip("\n"))
        return
    console = Console(width=160)
    for k, rs in rows.items():
        table = Table(title=f"{k} ({len(rs)})", show_lines=False)
        for column in rs[0]:
            table.add_column(column)
        for r in rs:
            table.add_row(*(_cell(v) for v in r.values()))
        console.print(table)


def _list_reference(kind: str, as_json: bool, as_csv: bool) -> None:
    """A reference table: every column as CSV or JSON (units in the headers), its key columns as a table."""
    table = reference_table(kind)
    headers = {name: f"{name} [{table[name].unit:s}]" if table[name].unit else name for name in table.colnames}
    if as_json:
        rows = [{name: jsonable(row[name] * table[name].unit if table[name].unit else row[name]) for name in table.colnames}
                for row in table]
        typer.echo(json.dumps({kind: rows, "description": table.meta.get("description", "")}, indent=2))
        return
    if as_csv:
        buffer = io.StringIO()
        writer = csv.writer(buffer)
        writer.writerow(headers.values())
        for row in table:
            writer.writerow(["" if v != v else v for v in (row[name] for name in table.colnames)])
        typer.echo(buffer.getvalue().rstrip("\n"))
        return
    shown = Table(title=f"{kind} ({len(table)}): {table.meta.get('title', '')}", show_lines=False)
    for name in LISTED[kind]:
        shown.add_column(headers[name], overflow="fold")
    for row in table:
        shown.add_row(*("" if row[name] != row[name] else f"{row[name]:.4g}" if table[name].unit else str(row[name])
                        for name in LISTED[kind]))
    console = Console(width=160)
    console.print(shown)
    console.print(table.meta.get("description", ""))


@catalog_app.command("show")
def show_command(
    name: Annotated[
        str, typer.Argument(help="Entry name in any catalogue (case-insensitive; aliases such as 'glass', '67P').")
    ],
    kind: Annotated[
        str | None, typer.Option(help="regolith, bodies or probes: the catalogue to look in (default: every one).")
    ] = None,
    as_json: Annotated[bool, typer.Option("--json", help="Print JSON.")] = False,
    catalog: CatalogOption = None,
):
    """Show every field of one entry with its unit, error or range, status and source (every entry of that name,
    such as the body and the regolith analogue 'ryugu', unless --kind picks one)."""
    if kind is not None and kind not in KINDS:
        raise typer.BadParameter(f"'{kind}' is not one of {', '.join(KINDS)}", param_hint="--kind")
    found = catalog_entry(name, kind, catalogs=catalog or [])
    if as_json:
        if len(found) > 1:
            kinds = " and ".join(k for k, _, _ in found)
            raise typer.BadParameter(f"'{name}' is in {kinds}: choose one with --kind", param_hint="--kind")
        kind, entry, rows = found[0]
        typer.echo(
            json.dumps({"kind": kind, "fields": [{k: jsonable(v) for k, v in r.items()} for r in rows]}, indent=2)
        )
        return
    for kind, entry, fields in found:
        table = Table(title=f"{kind}: {entry.display_name}")
        for column in ("field", "value", "error / range", "status", "source"):
            table.add_column(column, overflow="fold")
        for r in fields:
            spread = ""
            if r["error"] is not None:
                spread = f"+- {_cell(r['error'])}"
            elif r["low"] is not None or r["high"] is not None:
                spread = f"{_cell(r['low']) or '?'} to {_cell(r['high']) or '?'}"
            status = r["status"] + (" [ASSUMED]" if r["assumed"] else " [PLACEHOLDER]" if r["placeholder"] else "")
            table.add_row(r["field"], _cell(r["value"]), spread, status, r["source"])
        Console(width=160).print(table)


@catalog_app.command("validate")
def validate_command(path: Annotated[Path, typer.Argument(help="ECSV catalogue to check.")]):
    """Check a user catalogue: columns, units, numbers, signs, nominal values within their ranges, values the model
    represents, and unique names. Exit 1 with the first problem."""
    kind, entries = validate_catalog(path)
    typer.echo(f"{path}: valid {kind} catalogue with {entries} entries")
