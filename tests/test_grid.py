"""Grid specifications: lists and ranges with units, name lists, and the errors of bad grids."""

import astropy.units as u
import numpy as np
import pytest

from touchdown.catalogue import load_catalog
from touchdown.exceptions import InputError, QuantityFormatError, UnknownNameError
from touchdown.workflows.trade.grid import parse_names, parse_values

SPEED = u.m / u.s


@pytest.mark.parametrize(
    ("spec", "expected"),
    [
        ("0.05, 0.1, 0.2 m/s", [0.05, 0.1, 0.2]),
        ("5 cm/s, 0.2 m/s", [0.05, 0.2]),
        ("0.1,0.2", [0.1, 0.2]),  # bare numbers are SI
        ("1e-3 m/s", [1e-3]),
        ("2e-3, 1e-2 km/s", [2.0, 10.0]),
        ("0:1:3", [0.0, 0.5, 1.0]),
        ("0.05:1:20 m/s", np.linspace(0.05, 1, 20)),
        ("log:1 cm/s:1 m/s:3", [0.01, 0.1, 1.0]),
        ("log:0.01:1:3 m/s", [0.01, 0.1, 1.0]),
        ("0.3:0.3:1", [0.3]),
        (0.3, [0.3]),
        (["1 m/s", "20 cm/s", 3], [1.0, 0.2, 3.0]),
    ],
)
def test_values(spec, expected):
    np.testing.assert_allclose(parse_values(spec, SPEED, "speed"), expected, rtol=1e-15)


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("", "at least one value"),
        ([], "at least one value"),
        ("1:0:3 m/s", "below start"),
        ("0:1:0", "at least 1"),
        ("0:1:1.5", "must be an integer"),
        ("0:1:1", "count of 1 needs start = stop"),
        ("log:0:1:3", "log range needs start > 0"),
        ("1,,2", "empty item"),
        ("1:2", "a range is"),
        ("-0.5", "must be >= 0"),
    ],
)
def test_bad_values(spec, message):
    with pytest.raises(InputError, match=message):
        parse_values(spec, SPEED, "speed")


def test_negative_heights_and_wrong_units():
    with pytest.raises(InputError, match="drop height: values must be >= 0"):
        parse_values("-1:2:4 m", u.m, "drop height")
    with pytest.raises(QuantityFormatError, match="not a speed"):
        parse_values("1 kg, 2 kg", SPEED, "speed")
    with pytest.raises(InputError, match="> 0"):
        parse_values("0, 1", u.m, "limit", allow_zero=False)


def test_names():
    catalog = load_catalog()
    assert parse_names(catalog, "probes", "MASCOT, philae", "probe") == ("mascot", "philae")
    assert parse_names(catalog, "probes", "all", "probe") == tuple(catalog.names("probes"))
    assert parse_names(catalog, "bodies", "home", "body", keywords=("home",)) == ("home",)
    with pytest.raises(UnknownNameError, match="closest: mascot"):
        parse_names(catalog, "probes", "mascott", "probe")
    with pytest.raises(InputError, match="at least one name"):
        parse_names(catalog, "probes", "", "probe")
    with pytest.raises(InputError, match="listed twice"):
        parse_names(catalog, "probes", "mascot,MASCOT", "probe")
    with pytest.raises(InputError, match="stands alone"):
        parse_names(catalog, "bodies", "home,ryugu", "body", keywords=("home",))
