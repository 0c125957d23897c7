"""Catalogues: every row loads with units and matches the reference tables; malformed files are rejected clearly."""

import json
import math
from pathlib import Path

import astropy.units as u
import pytest

from touchdown.catalogue import load_catalog, read_table
from touchdown.exceptions import CatalogError, UnknownNameError

# Okubo & Katsuragi (2022) Table 1 as printed: mu, mu_err, rho_g, rho_g_err, phi, phi_err, Y_g [kPa], Y_g_err [kPa]
TABLE1 = {
    "wet": (0.60, 0.02, 600, 30, 0.25, 0.01, 5.5, 1.5),
    "dry": (0.67, 0.03, 630, 30, 0.26, 0.01, 18, 7),
    "S650C02h": (0.53, 0.02, 660, 30, 0.28, 0.01, 92, 21),
    "S650C64h": (0.73, 0.03, 650, 60, 0.27, 0.02, 6.0e2, 3.7e2),
    "S750C01h": (0.87, 0.03, 700, 10, 0.29, 0.01, 3.5e3, 1.5e3),
    "S850C01h": (0.88, 0.03, 1390, 80, 0.58, 0.03, 3.9e4, 1.7e4),
    "glass_beads": (0.45, 0.02, 1500, 60, 0.63, 0.03, 1.5e5, 10.2e5),
}
# name: (GM m3/s2, g m/s2, g_min, g_max) from the body reference (nan: not given)
BODIES = {
    "ryugu": (30.0, 1.50e-4, 0.93e-4, 1.57e-4),
    "bennu": (4.892, 4.7e-5, 1.5e-5, 7.9e-5),  # nominal: the midpoint of the surface range (bodies.csv)
    "comet_67p": (666.2, 2.4e-4, math.nan, math.nan),
    "phobos": (7.127e5, 5.8e-3, 1.9e-3, 8.4e-3),
    "moon": (4.9028e12, 1.62, math.nan, math.nan),
    "mars": (4.282837e13, 3.73, 3.69, 3.73),
    "earth_lab": (3.986004418e14, 9.80665, 9.78, 9.83),
}
# name: (mass kg, contact diameter m, nominal speed m/s or nan, home body)
PROBES = {
    "mascot": (10, 0.325, 0.11, "ryugu"),
    "philae": (100, 1.0, 1.0, "comet_67p"),
    "osiris_rex_tagsam": (1300, 0.32, 0.10, "bennu"),
    "okubo2022_sphere": (1.126e-3, 0.0127, math.nan, "earth_lab"),
    "huygens": (200, 1.3, 4.6, "titan"),
    "juventas": (12, 0.253, 0.05, "dimorphos"),
}
PRINTED = 1e-12  # values are transcribed digit for digit: only float rounding may differ


def test_table1_rows_match_as_printed(catalog):
    for name, (mu, mu_e, rho, rho_e, phi, phi_e, y, y_e) in TABLE1.items():
        entry = catalog.get("regolith", name)
        assert entry.friction.quantity.unit == u.one
        assert entry.friction.quantity.value == pytest.approx(mu, rel=PRINTED)
        assert entry.friction.error.value == pytest.approx(mu_e, rel=PRINTED)
        assert entry.bulk_density.quantity.to_value(u.kg / u.m**3) == pytest.approx(rho, rel=PRINTED)
        assert entry.bulk_density.error.to_value(u.kg / u.m**3) == pytest.approx(rho_e, rel=PRINTED)
        assert entry.packing_fraction.quantity.value == pytest.approx(phi, rel=PRINTED)
        assert entry.packing_fraction.error.value == pytest.approx(phi_e, rel=PRINTED)
        assert entry.grain_strength.quantity.to_value(u.kPa) == pytest.approx(y, rel=PRINTED)
        assert entry.grain_strength.error.to_value(u.kPa) == pytest.approx(y_e, rel=PRINTED)
        assert entry.friction.status == "measured"


def test_glass_bead_error_is_kept_and_flagged(catalog):
    glass = catalog.get("regolith", "glass")
    assert glass.grain_strength.error > glass.grain_strength.quantity
    assert "exceeds" in glass.flags


def test_body_analogues_exist_and_assumptions_are_visible(catalog):
    for body in ("ryugu", "bennu", "comet_67p", "phobos", "moon", "mars"):
        entry = catalog.get("regolith", body)
        for name in ("friction", "bulk_density", "grain_strength"):
            value = getattr(entry, name)
            assert value.status in ("measured", "estimated", "assumed")
            assert value.source
            assert value.error is not None or value.low is not None
    ryugu = catalog.get("regolith", "ryugu")
    assert set(ryugu.assumed_inputs) == {"friction", "bulk_density"}
    assert "[ASSUMED]" in ryugu.friction.describe()


def test_bodies_match_reference(catalog):
    for name, (gm, g, gmin, gmax) in BODIES.items():
        body = catalog.get("bodies", name)
        assert body.gm.quantity.to_value(u.m**3 / u.s**2) == pytest.approx(gm, rel=PRINTED)
        assert body.gravity.quantity.to_value(u.m / u.s**2) == pytest.approx(g, rel=PRINTED)
        if math.isnan(gmin):
            assert body.gravity_min is None and body.gravity_max is None
        else:
            assert body.gravity_min.to_value(u.m / u.s**2) == pytest.approx(gmin, rel=PRINTED)
            assert body.gravity_max.to_value(u.m / u.s**2) == pytest.approx(gmax, rel=PRINTED)
    assert len(catalog.bodies) == 16


def test_probes_match_reference_and_placeholders_are_flagged(catalog):
    for name, (mass, diameter, speed, body) in PROBES.items():
        probe = catalog.get("probes", name)
        assert probe.mass.quantity.to_value(u.kg) == pytest.approx(mass, rel=PRINTED)
        assert probe.contact_diameter.quantity.to_value(u.m) == pytest.approx(diameter, rel=PRINTED)
        assert probe.body == body
        if math.isnan(speed):
            assert probe.contact_speed is None
        else:
            assert probe.contact_speed.quantity.to_value(u.m / u.s) == pytest.approx(speed, rel=PRINTED)
    assert catalog.get("probes", "philae").placeholders == ["contact_diameter"]
    assert catalog.get("probes", "juventas").placeholders == ["contact_speed"]
    assert catalog.get("probes", "mascot").placeholders == []
    assert len(catalog.probes) == 12


def test_table2_experiments_load_in_si():
    from astropy.table import Table

    from touchdown._resources import catalog_dir

    table = Table.read(catalog_dir() / "experiments" / "okubo2022_table2.ecsv", format="ascii.ecsv")
    assert len(table) == 42
    assert table["z_max"].unit == u.m and table["k"].unit == u.kg / u.s**2
    assert table.meta["projectile"]["diameter_m"] == 0.0127
    assert sum(~(table["d1"] == table["d1"])) == 6  # six rows with z_max < 2 mm were not fitted


@pytest.mark.parametrize(
    "name, key", [("Glass", "glass_beads"), ("67P", "comet_67p"), ("RYUGU", "ryugu"), ("s850c01h", "S850C01h")]
)
def test_names_are_case_insensitive_with_aliases(catalog, name, key):
    (kind, entry), *_ = catalog.find(name)
    assert entry.name == key


def test_a_shared_name_finds_every_entry(catalog):
    """Issue 12: 'ryugu' is a regolith analogue and a body; both must be reachable."""
    assert [kind for kind, _ in catalog.find("ryugu")] == ["regolith", "bodies"]
    assert [kind for kind, _ in catalog.find("ryugu", "bodies")] == ["bodies"]


def test_unknown_name_lists_closest(catalog):
    with pytest.raises(UnknownNameError, match="closest: mascot"):
        catalog.get("probes", "mascott")


GOOD = """# %ECSV 1.0
# ---
# datatype:
# - {name: name, datatype: string}
# - {name: friction, datatype: float64}
# - {name: bulk_density, unit: kg / m3, datatype: float64}
# - {name: grain_strength, unit: Pa, datatype: float64}
# schema: astropy-2.0
name friction bulk_density grain_strength
lab_sand 0.6 1600 1e6
"""


def _write(tmp_path, text, name="user.ecsv") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_user_catalogue_adds_and_overrides(tmp_path):
    extra = GOOD + "ryugu 0.9 800 5e5\n"
    catalog = load_catalog([_write(tmp_path, extra)])
    assert catalog.get("regolith", "lab_sand").bulk_density.quantity == 1600 * u.kg / u.m**3
    assert catalog.get("regolith", "ryugu").friction.quantity.value == 0.9
    assert "glass_beads" in catalog.regolith


@pytest.mark.parametrize(
    "edit, message",
    [
        (
            lambda t: (
                t.replace("# - {name: grain_strength, unit: Pa, datatype: float64}\n", "")
                .replace(" grain_strength", "")
                .replace(" 1e6", "")
            ),
            "cannot tell which catalogue|missing column 'grain_strength'",
        ),
        (lambda t: t.replace("unit: Pa", "unit: m"), "column 'grain_strength' has unit 'm'"),
        (
            lambda t: t.replace("{name: bulk_density, unit: kg / m3,", "{name: bulk_density,"),
            "column 'bulk_density' has no unit",
        ),
        (lambda t: t + "lab_sand 0.5 1500 1e6\n", "row 2, column 'name': duplicate name 'lab_sand'"),
        (lambda t: t.replace("1600 1e6", "dense 1e6"), "row 1, column 'bulk_density': 'dense' is not a number"),
        (lambda t: t.replace("1600 1e6", "-1600 1e6"), r"row 1 \('lab_sand'\), column 'bulk_density': must be > 0"),
        (lambda t: t.replace("0.6 1600", "0 1600"), r"row 1 \('lab_sand'\), column 'friction': must be > 0"),
        (lambda t: t.replace("0.6 1600", "-0.2 1600"), "column 'friction': must be > 0"),
    ],
)
def test_malformed_catalogue_names_file_row_and_column(tmp_path, edit, message):
    path = _write(tmp_path, edit(GOOD))
    with pytest.raises(CatalogError, match=message) as info:
        read_table(path)
    assert str(path) in str(info.value)


PROBE = """# %ECSV 1.0
# ---
# datatype:
# - {name: name, datatype: string}
# - {name: mass, unit: kg, datatype: float64}
# - {name: contact_diameter, unit: m, datatype: float64}
# schema: astropy-2.0
name mass contact_diameter
"""


@pytest.mark.parametrize(
    "row, column", [("lander 0 0.3", "mass"), ("lander 5 0", "contact_diameter"), ("lander -5 0.3", "mass")]
)
def test_zero_or_negative_mass_and_diameter_rejected(tmp_path, row, column):
    with pytest.raises(CatalogError, match=f"row 1 .*column '{column}': must be > 0"):
        read_table(_write(tmp_path, PROBE + row + "\n"))


def test_catalogues_are_not_read_at_import():
    import subprocess
    import sys

    code = (
        "import astropy.table as T\n"
        "def refuse(*a, **k): raise RuntimeError('catalogue read at import')\n"
        "T.Table.read = refuse\n"
        "import touchdown, touchdown.catalogue, touchdown.workflows, touchdown.cli, touchdown.plots\n"
        "print('ok')"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "ok"


def test_low_gravity_evidence_and_real_touchdowns_are_catalogued(capsys):
    """Issue 13: the low-gravity studies and the real touchdowns, with units, status and source per row, listed by
    `touchdown catalog list evidence|touchdowns` (CSV and JSON without NaN: unknown values are empty or null)."""
    from touchdown.catalogue.evidence import read_reference
    from touchdown.cli import main

    evidence = read_reference("evidence")
    assert len(evidence) == 9 and evidence["gravity_min"].unit == u.m / u.s**2
    murdoch = evidence[list(evidence["study"]).index("murdoch2017")]
    assert (murdoch["gravity_min"], murdoch["gravity_max"], murdoch["speed_max"]) == (0.2, 1.0, 0.4)
    assert "independent of the effective gravity" in murdoch["finding"] and murdoch["status"].startswith("R ")
    touchdowns = read_reference("touchdowns")
    assert list(touchdowns["event"]) == [
        "huygens_titan",
        "philae_td1_agilkia",
        "philae_td2_skulltop",
        "osiris_rex_tag_bennu",
        "mascot_ryugu",
    ]
    philae = touchdowns[1]
    assert philae["surface_strength"] == 1700 and "upper bound" in philae["strength_status"]
    assert touchdowns["contact_speed"].unit == u.m / u.s and all(touchdowns["caveat"])
    assert main(["catalog", "list", "touchdowns", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["touchdowns"][0]["contact_diameter"] == {"value": None, "unit": "m"}
    assert main(["catalog", "list", "evidence", "--csv"]) == 0
    assert capsys.readouterr().out.splitlines()[0].startswith("study,kind,projectile,target,gravity_range,gravity_min [m / s2]")


def test_every_reference_table_reads_with_its_units_and_lists(capsys):
    """Every reference table (the discrete-element series and their traces among them) is shipped, reads with the
    units its registry names and lists its key columns from the command line."""
    from touchdown.catalogue.evidence import LISTED, REFERENCES, read_reference
    from touchdown.cli import main

    assert set(LISTED) == set(REFERENCES)
    for name in REFERENCES:
        table = read_reference(name)
        assert len(table) > 0 and set(LISTED[name]) <= set(table.colnames), name
        assert main(["catalog", "list", name, "--csv"]) == 0
        assert len(capsys.readouterr().out.splitlines()) == len(table) + 1, name
