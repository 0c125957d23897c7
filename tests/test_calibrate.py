"""Calibration: the seed's constants are recovered, a synthetic table's constants lie in their bootstrap intervals."""

import astropy.units as u
import numpy as np
import pytest
from astropy.table import Table

from touchdown.cli import main
from touchdown.exceptions import InputError
from touchdown.kernels import penetration
from touchdown.physics import load_model
from touchdown.physics.drag import drag_parameters
from touchdown.workflows.calibrate.calibration import calibrate
from touchdown.workflows.calibrate.experiments import load_experiments

#: Okubo & Katsuragi (2022), Eq. 7.
C_PAPER, C_ERR, ALPHA_PAPER, ALPHA_ERR = 2.4, 0.3, 0.32, 0.03


@pytest.fixture(scope="module")
def seed_calibration(catalog, model):
    return calibrate(load_experiments(catalog), model, bootstrap=300, seed=11)


def test_seed_constants_within_the_papers_errors(seed_calibration):
    c = seed_calibration.constants
    assert abs(c["strength_coefficient"] - C_PAPER) <= C_ERR
    assert abs(c["strength_exponent"] - ALPHA_PAPER) <= ALPHA_ERR
    assert seed_calibration.fracture_rows == 19
    assert 0.5 < c["rigid_ratio"] < 0.9  # Table 2's rigid rows have k/k_s = 0.25-0.89
    assert 0.4 < c["d1_factor"] < 0.55  # the seed's d1/d1s ~ 0.5
    lo, hi = seed_calibration.intervals["strength_exponent"]
    assert lo < c["strength_exponent"] < hi


def test_cross_validation_is_reported_and_worse_than_in_sample(seed_calibration):
    assert 0 < seed_calibration.in_sample_rms <= seed_calibration.cross_validated_rms < 0.2


def test_model_file_round_trip(seed_calibration, tmp_path):
    path = tmp_path / "model.toml"
    path.write_text(seed_calibration.to_toml())
    model = load_model(path)
    assert model.strength_exponent.value == seed_calibration.constants["strength_exponent"]
    assert model.reference_pressure.value == 1000.0
    assert model.domain["contact_speed"] == [0.35, 2.5]


def _synthetic_table(catalog, model, truth, path, seed=5):
    """Drops of the seed's sphere into its seven targets with known constants and 10 % log-normal scatter in d1, k."""
    rng = np.random.default_rng(seed)
    names = ["wet", "dry", "S650C02h", "S650C64h", "S750C01h", "S850C01h", "glass_beads"]
    speeds = np.array([0.6, 0.85, 1.2, 1.75, 2.45])
    target = np.repeat(names, speeds.size)
    v0 = np.tile(speeds, len(names))
    grains = [catalog.get("regolith", n) for n in target]
    mu = np.array([g.friction.quantity.value for g in grains])
    rho = np.array([g.bulk_density.quantity.si.value for g in grains])
    y_g = np.array([g.grain_strength.quantity.si.value for g in grains])
    mass, diameter, gravity = 1.126e-3, 0.0127, 9.8
    d1, k, *_ = drag_parameters(model, mass, diameter, gravity, v0, mu, rho, y_g, **truth)
    d1 = d1 * np.exp(rng.normal(0, 0.1, d1.size))
    k = k * np.exp(rng.normal(0, 0.1, k.size))
    z = penetration(mass, d1, k, gravity, v0).z_max
    table = Table(
        {
            "target": target,
            "contact_speed": v0 * u.m / u.s,
            "contact_speed_err": 0.02 * v0 * u.m / u.s,
            "z_max": z * u.m,
            "d1": d1 * u.m,
            "k": k * u.kg / u.s**2,
            "k_err": 0.1 * k * u.kg / u.s**2,
        }
    )
    table.meta = {"projectile": {"mass_kg": mass, "diameter_m": diameter}, "gravity_m_s2": gravity}
    table.write(path, format="ascii.ecsv")
    return path


def test_synthetic_constants_recovered_within_bootstrap_intervals(catalog, model, tmp_path):
    truth = {"strength_coefficient": 3.0, "strength_exponent": 0.25, "rigid_ratio": 0.8, "d1_factor": 0.6}
    path = _synthetic_table(catalog, model, truth, tmp_path / "lab.ecsv")
    result = calibrate(load_experiments(catalog, path), model, bootstrap=300, seed=2)
    for name, value in truth.items():
        lo, hi = result.intervals[name]
        assert lo <= value <= hi, (name, value, lo, hi)


@pytest.mark.parametrize(
    "edit, message",
    [
        (lambda t: t.remove_column("k"), "missing column 'k'"),
        (lambda t: setattr(t["z_max"], "unit", u.s), "column 'z_max' needs a unit"),
        (lambda t: t.meta.pop("gravity_m_s2"), "metadata needs"),
    ],
)
def test_malformed_table_is_a_clear_error(catalog, model, tmp_path, edit, message):
    truth = {"strength_coefficient": 3.0, "strength_exponent": 0.25, "rigid_ratio": 0.8, "d1_factor": 0.6}
    path = _synthetic_table(catalog, model, truth, tmp_path / "lab.ecsv")
    table = Table.read(path, format="ascii.ecsv")
    edit(table)
    table.write(path, format="ascii.ecsv", overwrite=True)
    with pytest.raises(InputError, match=message):
        load_experiments(catalog, path)


def test_cli_calibrate_writes_model_and_refuses_overwrite(tmp_path, capsys):
    out = tmp_path / "model.toml"
    assert main(["calibrate", "--bootstrap", "50", "--out", str(out)]) == 0
    assert 'name = "calibrated"' in out.read_text() and "strength_coefficient" in capsys.readouterr().out
    assert main(["predict", "--model", str(out)]) == 0
    assert "z_max" in capsys.readouterr().out
    written = out.read_text()
    assert main(["calibrate", "--bootstrap", "50", "--out", str(out)]) == 1
    assert "give --force" in capsys.readouterr().err and out.read_text() == written
    out.write_text("old")
    assert main(["calibrate", "--bootstrap", "50", "--out", str(out), "--force"]) == 0
    assert out.read_text() == written  # the same seed writes the same file
