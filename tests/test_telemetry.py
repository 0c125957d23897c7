"""Telemetry files: units in headers, bad data gets a clear message naming what is wrong."""

import astropy.units as u
import numpy as np
import pytest
from astropy.table import Table

from touchdown.exceptions import InputError
from touchdown.workflows.invert.telemetry import read_telemetry


def _write(tmp_path, text, name="record.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_units_are_converted_to_si(tmp_path):
    record = read_telemetry(_write(tmp_path, "time [ms],depth [mm]\n0,0\n0.5,0.6\n1.0,1.1\n"))
    assert record.quantity == "depth" and record.unit == u.m
    assert np.allclose(record.time, [0, 5e-4, 1e-3]) and np.allclose(record.values, [0, 6e-4, 1.1e-3])
    assert record.regular and record.dropped == 0


def test_acceleration_in_standard_gravity(tmp_path):
    record = read_telemetry(_write(tmp_path, "time [s],acceleration [g0]\n0,1\n0.1,2\n"))
    assert record.values[1] == pytest.approx(2 * 9.80665)


def test_nan_rows_dropped_and_counted(tmp_path):
    record = read_telemetry(_write(tmp_path, "time [s],velocity [m/s]\n0,1\n0.1,nan\n0.2,inf\n0.3,0.5\n0.4,x\n"))
    assert record.dropped == 3 and record.time.tolist() == [0.0, 0.3]


def test_ecsv_is_read(tmp_path):
    path = tmp_path / "record.ecsv"
    Table({"time": [0, 1, 2] * u.ms, "velocity": [1.0, 0.8, 0.5] * u.m / u.s}).write(path, format="ascii.ecsv")
    record = read_telemetry(path)
    assert record.quantity == "velocity" and record.time[-1] == pytest.approx(2e-3)


@pytest.mark.parametrize(
    "text, message",
    [
        ("", "empty"),
        ("time [s],depth [m]\n", "no data rows"),
        ("depth [m]\n0\n", "missing column 'time"),
        ("time [s],height [m]\n0,0\n", "needs exactly one of"),
        ("time [s],depth [m],velocity [m/s]\n0,0,1\n", "found depth, velocity"),
        ("time [s],depth [parsecs]\n0,0\n", "unknown unit"),
        ("time [s],depth [kg]\n0,0\n", "not convertible"),
        ("time,depth [m]\n0,0\n", "has no unit"),
        ("time [s],depth [m]\n0,0\n0.2,1\n0.1,2\n", r"not sorted: row 3 \(0.1 s\) comes after row 2"),
        ("time [s],depth [m]\n0,0\n0.1,1\n0.1,2\n", "duplicate time 0.1 s at rows 2 and 3"),
        ("time [s],depth [m]\nnan,0\n", "every row"),
    ],
)
def test_bad_files_get_clear_messages(tmp_path, text, message):
    with pytest.raises(InputError, match=message):
        read_telemetry(_write(tmp_path, text))


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        read_telemetry(tmp_path / "none.csv")


def test_simulated_records_read_back(tmp_path, catalog, model):
    import warnings

    from touchdown.workflows import build_scene
    from touchdown.workflows.invert.simulate import simulate
    from touchdown.workflows.predict import predict

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        truth = predict(
            build_scene(catalog, probe="okubo2022_sphere", regolith="wet", contact_speed=1.2 * u.m / u.s), model
        )
    path = tmp_path / "sim.csv"
    simulate(truth, "depth", rate=12000, pre_contact=1e-3).table.to_csv(path, index=False)
    record = read_telemetry(path)
    assert record.quantity == "depth" and record.regular
    assert record.values.max() == pytest.approx(truth.z_max.value, rel=1e-9)
