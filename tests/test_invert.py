"""`touchdown invert`: simulate then invert recovers the grain strength; JSON keys; bad input."""

import json

import pytest

from touchdown.cli import main


def _simulate(tmp_path, capsys, *extra, regolith="wet", speed="1.77 m/s"):
    path = tmp_path / "record.csv"
    args = [
        "simulate",
        "--probe",
        "okubo2022_sphere",
        "--regolith",
        regolith,
        "--speed",
        speed,
        "--rate",
        "12 kHz",
        "--pre-contact",
        "3 ms",
        "--seed",
        "1",
        "--out",
        str(path),
        *extra,
    ]
    assert main(args) == 0
    capsys.readouterr()
    return path


def _invert(capsys, path, *extra, regolith="wet"):
    code = main(
        ["invert", str(path), "--probe", "okubo2022_sphere", "--body", "earth_lab", "--regolith", regolith, "--seed", "2",
         "--json", *extra]
    )
    out = capsys.readouterr()
    return code, (json.loads(out.out) if code == 0 else out.err)


def test_camera_track_round_trip(tmp_path, capsys):
    path = _simulate(tmp_path, capsys, "--noise", "30 um")
    code, result = _invert(capsys, path)
    assert code == 0
    assert set(result["d1"]) == {"value", "unit", "stderr"} and result["method"] == "trajectory"
    assert result["regime"] == "fracture"
    strength = result["grain_strength"]
    assert strength["low95"] < 5.5e3 < strength["high95"]  # Table 1: wet grains, 5.5 kPa
    assert {"median", "low68", "high68", "low95", "high95", "unit"} <= set(strength)
    assert result["contact"]["how"].startswith("depth crosses the surface")


def test_accelerometer_round_trip(tmp_path, capsys):
    path = _simulate(tmp_path, capsys, "--quantity", "acceleration", "--accelerometer", "--noise", "2 m/s2")
    code, result = _invert(capsys, path, "--accelerometer", "--impact-speed", "1.77 m/s")
    assert code == 0 and result["method"] == "trajectory"  # auto: the contact fitted with d1 and k (issue 20)
    assert result["grain_strength"]["low95"] < 5.5e3 < result["grain_strength"]["high95"]


def test_rigid_grains_give_a_lower_bound(tmp_path, capsys):
    path = _simulate(tmp_path, capsys, regolith="glass", speed="1.0 m/s")
    code, result = _invert(capsys, path, regolith="glass")
    assert code == 0 and result["regime"] == "rigid"
    assert set(result["grain_strength"]) == {"lower_bound", "lower_bound_84", "unit", "reason"}


@pytest.mark.parametrize(
    "extra, message", [(["--method", "magic"], "method must be"), (["--accelerometer"], "acceleration records only")]
)
def test_bad_options(tmp_path, capsys, extra, message):
    path = _simulate(tmp_path, capsys)
    code, err = _invert(capsys, path, *extra)
    assert code == 1 and message in err


def test_acceleration_needs_the_speed(tmp_path, capsys):
    path = _simulate(tmp_path, capsys, "--quantity", "acceleration")
    code, err = _invert(capsys, path)
    assert code == 1 and "needs --impact-speed" in err


def test_bootstrap_and_plot(tmp_path, capsys):
    path = _simulate(tmp_path, capsys, "--noise", "30 um")
    figure = tmp_path / "fit.png"
    code, result = _invert(capsys, path, "--bootstrap", "30", "--plot", str(figure))
    assert code == 0 and figure.stat().st_size > 1000
    boot = result["bootstrap"]
    assert boot["resamples"] >= 25 and boot["k_stderr"] > 0 and -1 <= boot["correlation"] <= 1
