"""Table output: every format written and read back, units kept, atomic writes, no overwrite without force."""

import json
from html.parser import HTMLParser

import numpy as np
import pandas as pd
import pytest
from astropy.table import Table

from touchdown.exceptions import InputError
from touchdown.workflows.trade import tables
from touchdown.workflows.trade.tables import FORMATS, table_format, write_table


@pytest.fixture
def frame():
    return pd.DataFrame(
        {
            "probe": pd.Categorical(["mascot", "philae", "mascot"]),
            "contact_speed [m/s]": [0.1, 0.5, 1.0],
            "z_max [m]": [0.146, np.nan, 0.21],
            "peak_deceleration_g0 [g0]": [0.02, 0.6, 2.2],
            "k_over_ks": [1.0, 2.1, 3.1],
            "buried": [False, True, False],
        }
    )


class _Rows(HTMLParser):
    rows = 0

    def handle_starttag(self, tag, attrs):
        self.rows += tag == "tr"


@pytest.mark.parametrize("fmt", FORMATS)
def test_round_trip(frame, tmp_path, fmt):
    path = tmp_path / f"table.{fmt}"
    assert write_table(frame, path, meta={"model": "okubo2022"}) == fmt
    if fmt == "csv":
        back = pd.read_csv(path)
        assert list(back.columns) == list(frame.columns)
        np.testing.assert_array_equal(back["z_max [m]"], frame["z_max [m]"])
    elif fmt == "parquet":
        back = pd.read_parquet(path)
        np.testing.assert_array_equal(back["contact_speed [m/s]"], frame["contact_speed [m/s]"])
        import pyarrow.parquet as pq

        schema = pq.read_schema(path)
        assert schema.field("z_max [m]").metadata[b"unit"] == b"m"
        assert json.loads(schema.metadata[b"touchdown"])["model"] == "okubo2022"
    elif fmt == "ecsv":
        back = Table.read(path, format="ascii.ecsv")
        assert str(back["z_max"].unit) == "m" and str(back["contact_speed"].unit) == "m / s"
        assert list(back["probe"]) == ["mascot", "philae", "mascot"] and back.meta["model"] == "okubo2022"
        assert "standard gravity" in back["peak_deceleration_g0"].description
    elif fmt == "json":
        data = json.loads(path.read_text())
        assert data["units"]["z_max"] == "m" and data["units"]["probe"] is None
        assert data["rows"][1]["z_max"] is None and data["rows"][1]["buried"] is True and data["model"] == "okubo2022"
    elif fmt == "md":
        lines = path.read_text().splitlines()
        assert len(lines) == 2 + len(frame) and lines[0].startswith("| probe | contact_speed [m/s]")
    elif fmt == "tex":
        text = path.read_text()
        assert text.count(r"\\") == 1 + len(frame) and r"contact\_speed [m/s]" in text and r"\toprule" in text
    else:
        parser = _Rows()
        parser.feed(path.read_text())
        assert parser.rows == 1 + len(frame)


def test_format_from_option_or_extension(tmp_path):
    assert table_format(tmp_path / "a.PQ") == "parquet"
    assert table_format(tmp_path / "a.txt", "MD") == "md"
    with pytest.raises(InputError, match="cannot tell the format"):
        table_format(tmp_path / "a.txt")
    with pytest.raises(InputError, match="unknown table format"):
        table_format(tmp_path / "a.csv", "xlsx")


def test_no_overwrite_without_force(frame, tmp_path):
    path = tmp_path / "t.csv"
    path.write_text("keep me")
    with pytest.raises(InputError, match="exists: give `force`"):
        write_table(frame, path)
    assert path.read_text() == "keep me"
    write_table(frame, path, force=True)
    assert len(pd.read_csv(path)) == 3
    with pytest.raises(InputError, match="does not exist"):
        write_table(frame, tmp_path / "missing" / "t.csv")


def test_interrupted_write_leaves_nothing(frame, tmp_path, monkeypatch):
    path = tmp_path / "t.md"
    path.write_text("old table")

    def broken(_frame):
        raise KeyboardInterrupt  # as if the user pressed Ctrl-C halfway

    monkeypatch.setattr(tables, "_markdown", broken)
    with pytest.raises(KeyboardInterrupt):
        write_table(frame, path, force=True)
    assert path.read_text() == "old table"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.md"]  # no temporary left behind


def test_written_file_has_usual_permissions(frame, tmp_path):
    import os

    path = tmp_path / "t.csv"
    write_table(frame, path)
    umask = os.umask(0)
    os.umask(umask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask  # as with a plain open(), not mkstemp's private 0600
