"""The catalogues as functions: the entries of a kind (or a reference table), one entry's fields, a check of a
user catalogue (``touchdown catalog list|show|validate``)."""

from __future__ import annotations

from pathlib import Path

from ..catalogue import KINDS, load_catalog, read_table
from ..catalogue.evidence import LISTED, REFERENCES, read_reference
from ..catalogue.summary import jsonable, list_rows, show_fields
from ..exceptions import InputError

__all__ = ["KINDS", "LISTED", "REFERENCES", "catalog_entries", "catalog_entry", "jsonable", "reference_table",
           "validate_catalog"]


def catalog_entries(kind: str | None = None, *, catalogs=()) -> dict[str, list[dict]]:
    """The catalogue's entries with their key values as Quantities: ``touchdown catalog list`` as a function.

    Parameters
    ----------
    kind : {"regolith", "bodies", "probes"}, optional
        The catalogue to list; None (the default) lists all three.
    catalogs : sequence of str or Path, default ()
        Extra ECSV catalogues (validated as :func:`validate_catalog` does) adding entries or overriding shipped ones
        of the same name.

    Returns
    -------
    dict of str to list of dict
        By kind, one dict per entry: its name, key values as Quantities, and ``flags`` naming values whose status is
        assumed or a placeholder.

    Raises
    ------
    InputError
        ``kind`` is not one of the three (a reference table is read with :func:`reference_table`).
    CatalogError
        An extra catalogue is malformed.

    See Also
    --------
    catalog_entry : one entry with every field's unit, error, status and source.
    reference_table : the experiment and reference tables.

    Examples
    --------
    >>> import touchdown
    >>> probes = touchdown.catalog_entries("probes")["probes"]
    >>> "mascot" in [row["name"] for row in probes]
    True
    """
    if kind is not None and kind not in KINDS:
        raise InputError(f"`kind` '{kind}' is not one of {', '.join(KINDS)} (reference tables: "
                         f"{', '.join(REFERENCES)}, through reference_table)")
    catalog = load_catalog(catalogs)
    return {k: list_rows(catalog, k) for k in ([kind] if kind else KINDS)}


def reference_table(kind: str):
    """A reference table of the catalogue as an astropy Table: ``touchdown catalog list KIND`` for a reference table.

    Parameters
    ----------
    kind : str
        One of ``touchdown.api._catalog.REFERENCES``: 'evidence' (low-gravity studies), 'touchdowns' (real touchdowns
        with what they measured), 'restitution', 'dem_series' and 'dem_series_s850c01h' (the project's
        discrete-element gravity series, on the glass beads and on the S850C01h sand), 'dem_traces' and
        'dem_traces_s850c01h' (their probes' traces).

    Returns
    -------
    astropy.table.Table
        With its columns' units and descriptions, provenance per row and the table's description in ``meta``.

    Raises
    ------
    InputError
        ``kind`` is not a reference table.

    See Also
    --------
    catalog_entries : the regolith, body and probe catalogues.

    Examples
    --------
    >>> import touchdown
    >>> table = touchdown.reference_table("restitution")
    >>> "restitution" in table.colnames
    True
    """
    if kind not in REFERENCES:
        raise InputError(f"`kind` '{kind}' is not one of the reference tables {', '.join(REFERENCES)}")
    return read_reference(kind)


def catalog_entry(name: str, kind: str | None = None, *, catalogs=()) -> list[tuple[str, object, list[dict]]]:
    """Every entry called ``name``, with every field's unit, error or range, status and source: ``touchdown catalog
    show`` as a function.

    Parameters
    ----------
    name : str
        The entry's name, case-insensitive; aliases such as 'glass' or '67P' are understood.
    kind : {"regolith", "bodies", "probes"}, optional
        Look in this catalogue only; None (the default) looks in all three.
    catalogs : sequence of str or Path, default ()
        Extra ECSV catalogues adding or overriding entries.

    Returns
    -------
    list of (str, entry, list of dict)
        One tuple per match: its kind, the catalogue entry, and its fields (name, value with unit, error or range,
        status, source). Empty when nothing matches.

    Raises
    ------
    InputError
        ``kind`` is not one of the three.

    See Also
    --------
    catalog_entries : every entry of a kind.

    Examples
    --------
    >>> import touchdown
    >>> [kind for kind, _, _ in touchdown.catalog_entry("ryugu")]
    ['regolith', 'bodies']
    """
    if kind is not None and kind not in KINDS:
        raise InputError(f"`kind` '{kind}' is not one of {', '.join(KINDS)}")
    return [(k, entry, show_fields(entry)) for k, entry in load_catalog(catalogs).find(name, kind)]


def validate_catalog(path: str | Path) -> tuple[str, int]:
    """Check a user catalogue before using it: ``touchdown catalog validate`` as a function.

    The checks: the columns of its kind, their units, numbers where numbers belong, signs, each nominal value within
    its range, values the model represents, unique names.

    Parameters
    ----------
    path : str or Path
        An ECSV file of regolith, bodies or probes (the shipped files in catalogs/ are the templates).

    Returns
    -------
    (str, int)
        Its kind and its number of entries.

    Raises
    ------
    CatalogError
        The first problem found, naming the row and the column.

    See Also
    --------
    catalog_entries : ``catalogs=[path]`` adds a valid file to the shipped catalogues.
    """
    table = read_table(path)
    return table.meta["_kind"], len(table)
