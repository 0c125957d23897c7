"""Synthetic telemetry: consistent with the prediction it comes from, seeded noise, accelerometer convention."""

import warnings

import astropy.units as u
import numpy as np
import pytest

from touchdown.cli import main
from touchdown.exceptions import InputError
from touchdown.workflows import build_scene
from touchdown.workflows.invert.simulate import simulate
from touchdown.workflows.predict import predict


@pytest.fixture(scope="module")
def lab_prediction(catalog, model):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return predict(
            build_scene(catalog, probe="okubo2022_sphere", regolith="dry", contact_speed=1.22 * u.m / u.s), model
        )


def test_depth_record_matches_the_prediction(lab_prediction):
    record = simulate(lab_prediction, "depth", rate=12000, pre_contact=2e-3)
    t, z = record.table["time [s]"].to_numpy(), record.table["depth [m]"].to_numpy()
    assert t[0] == pytest.approx(-2e-3) and np.all(np.diff(t) > 0)
    assert z[t == 0][0] == 0.0
    assert z.max() == pytest.approx(lab_prediction.z_max.value, rel=1e-9)
    v0, g = lab_prediction.scene.contact_speed, lab_prediction.scene.gravity
    assert z[0] == pytest.approx(-v0 * 2e-3 + 0.5 * g * 4e-6, rel=1e-12)  # free fall before contact


def test_velocity_record_is_continuous_and_stops(lab_prediction):
    record = simulate(lab_prediction, "velocity", rate=20000)
    v = record.table["velocity [m/s]"].to_numpy()
    assert v[0] == pytest.approx(1.22) and v[-1] == 0.0 and np.all(v >= -1e-12)
    # no jumps: no step changes v by more than the peak deceleration allows
    assert np.max(np.abs(np.diff(v))) <= lab_prediction.peak_deceleration.value / 20000 * (1 + 1e-6)


def test_accelerometer_reads_specific_force(lab_prediction):
    record = simulate(lab_prediction, "acceleration", rate=5000, pre_contact=1e-3, accelerometer=True)
    t, f = record.table["time [s]"].to_numpy(), record.table["acceleration [m/s2]"].to_numpy()
    assert np.allclose(f[t < 0], 0.0)  # free fall
    assert f[-1] == pytest.approx(-lab_prediction.scene.gravity)  # at rest on the surface
    kinematic = simulate(lab_prediction, "acceleration", rate=5000).table["acceleration [m/s2]"].to_numpy()
    g = lab_prediction.scene.gravity
    assert kinematic[0] == pytest.approx(g - 1.22**2 / lab_prediction.d1.value, rel=1e-9)


def test_noise_is_seeded_and_has_its_sigma(lab_prediction):
    a = simulate(lab_prediction, "depth", rate=50000, noise=3e-5, seed=4).table["depth [m]"]
    b = simulate(lab_prediction, "depth", rate=50000, noise=3e-5, seed=4).table["depth [m]"]
    clean = simulate(lab_prediction, "depth", rate=50000).table["depth [m]"]
    assert a.equals(b)
    assert np.std(a - clean) == pytest.approx(3e-5, rel=0.1)


@pytest.mark.parametrize(
    "kw, message",
    [
        ({"quantity": "jerk"}, "quantity must be"),
        ({"rate": 0.0}, "rate"),
        ({"accelerometer": True}, "acceleration only"),
        ({"noise": -1.0}, "noise"),
    ],
)
def test_bad_options(lab_prediction, kw, message):
    with pytest.raises(InputError, match=message):
        simulate(lab_prediction, **kw)


def test_cli_simulate(tmp_path, capsys):
    out = tmp_path / "record.csv"
    assert (
        main(
            [
                "simulate",
                "--probe",
                "okubo2022_sphere",
                "--regolith",
                "wet",
                "--speed",
                "1.2 m/s",
                "--rate",
                "12 kHz",
                "--noise",
                "30 um",
                "--pre-contact",
                "2 ms",
                "--seed",
                "1",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    assert out.read_text().splitlines()[0] == "time [s],depth [m]"
    capsys.readouterr()
    assert main(["simulate", "--quantity", "jerk"]) == 2
    assert "'jerk' is not one of depth, velocity, acceleration" in capsys.readouterr().err
    assert main(["simulate", "--noise", "3 kg"]) == 2
    assert "--noise: '3 kg' is not a length" in capsys.readouterr().err
