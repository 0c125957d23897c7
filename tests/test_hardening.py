"""Issue 12 beyond the hostile table: the representable domain, result checks, free fall against the given gravity,
streamed trade tables and their size guard, outputs refused before any work, and a Dask scheduler without workers."""

import itertools

import astropy.units as u
import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from touchdown.exceptions import InputError, TouchdownError
from touchdown.kernels import penetration
from touchdown.physics.drag import drag_parameters
from touchdown.physics.validation import REPRESENTABLE, check_representable, require_finite
from touchdown.workflows import build_scene
from touchdown.workflows.invert.contact import free_fall
from touchdown.workflows.invert.inversion import invert
from touchdown.workflows.invert.simulate import simulate
from touchdown.workflows.invert.telemetry import Record
from touchdown.workflows.predict import predict
from touchdown.workflows.trade.run import REPORT_ROWS, run_trade, trade_size
from touchdown.workflows.trade.study import build_grid
from touchdown.workflows.trade.study_file import load_study

SCENE_INPUTS = ("mass", "diameter", "gravity", "contact_speed", "friction", "bulk_density", "grain_strength")


def _results(model, mass, diameter, gravity, speed, friction, density, strength):
    d1, k, *_ = drag_parameters(model, mass, diameter, gravity, speed, friction, density, strength)
    result = penetration(mass, d1, k, gravity, speed)
    return d1, k, result


def test_every_corner_of_the_representable_box_is_finite(model):
    """The box of REPRESENTABLE is what the kernels represent: at each of its 192 corners (with a contact speed of 0,
    1e-9 and the top), d1, k, z_max, t_stop and the peak deceleration are finite and z_max > 0 when the probe moves."""
    ranges = [REPRESENTABLE[name][:2] for name in SCENE_INPUTS]
    ranges[3] = (0.0, 1e-9, REPRESENTABLE["contact_speed"][1])
    for corner in itertools.product(*ranges):
        d1, k, result = _results(model, *corner)
        values = [d1, k, result.z_max, result.t_stop, result.peak_deceleration]
        assert all(np.isfinite(values)) and result.z_max > 0, corner


def test_every_corner_of_the_override_box_is_finite():
    """The same for the d1 and k overrides (d1 may also be inf: no inertial drag)."""
    box = {
        "mass": REPRESENTABLE["mass"][:2],
        "d1": (*REPRESENTABLE["d1"][:2], np.inf),
        "k": (1e-12, REPRESENTABLE["k"][1]),
        "gravity": REPRESENTABLE["gravity"][:2],
        "speed": (0.0, 1e-9, REPRESENTABLE["contact_speed"][1]),
    }
    for mass, d1, k, gravity, speed in itertools.product(*box.values()):
        result = penetration(mass, d1, k, gravity, speed)
        values = [result.z_max, result.t_stop, result.peak_deceleration]
        assert all(np.isfinite(values)) and result.z_max > 0 and result.t_stop > 0, (mass, d1, k, gravity, speed)


def _log_uniform(name):
    low, high, _ = REPRESENTABLE[name]
    return st.floats(np.log10(max(low, 1e-9)), np.log10(high)).map(lambda x: 10.0**x)


@settings(max_examples=300, derandomize=True, deadline=None)
@given(*(_log_uniform(name) for name in SCENE_INPUTS))
def test_inside_the_box_every_result_is_finite(model, mass, diameter, gravity, speed, friction, density, strength):
    d1, k, result = _results(model, mass, diameter, gravity, speed, friction, density, strength)
    require_finite("scene", d1=d1, k=k, z_max=result.z_max, t_stop=result.t_stop, peak=result.peak_deceleration)
    assert result.z_max > 0


def test_outside_the_box_is_an_error_naming_the_parameter_and_range(catalog):
    with pytest.raises(InputError, match=r"mass = 1e\+300 kg is outside .* \(1e-06 to 1e\+07 kg\)"):
        build_scene(catalog, mass=1e300 * u.kg, diameter=0.3 * u.m, body="ryugu", contact_speed=0.1 * u.m / u.s)
    with pytest.raises(InputError, match="contact_speed"):
        check_representable("contact_speed", np.array([0.1, 2e4]))


def test_a_non_finite_result_is_an_error_not_a_number():
    with pytest.raises(TouchdownError, match="z_max came out as nan"):
        require_finite("prediction", z_max=np.nan)
    with pytest.raises(TouchdownError, match="peak came out as -0.0001"):
        require_finite("prediction", peak=-1e-4)


def _lab_record(catalog, model, pre_contact=0.02, noise=3e-6):
    scene = build_scene(catalog, probe="okubo2022_sphere", regolith="wet", contact_speed=1.77 * u.m / u.s)
    table = simulate(predict(scene, model), "depth", rate=12000, noise=noise, pre_contact=pre_contact, seed=1).table
    record = Record("lab.csv", "depth", table.iloc[:, 0].to_numpy(), table.iloc[:, 1].to_numpy(), 0)
    return scene, record


def test_free_fall_is_measured_and_checked_against_the_given_gravity(catalog, model):
    scene, record = _lab_record(catalog, model)
    fall = free_fall(record, 0.0)
    assert fall.samples == 240 and fall.acceleration == pytest.approx(9.80665, abs=4 * fall.stderr)
    inversion = invert(record, scene, model, seed=1)
    assert not [w for w in inversion.warnings if "falls at" in w]
    # the contact time refined by the free-fall fit lands a hair after the sample at t = 0 (z = 0): it counts too
    assert inversion.to_dict()["free_fall_acceleration"]["samples"] == 241
    at_ryugu = build_scene(
        catalog, probe="okubo2022_sphere", regolith="wet", body="ryugu", contact_speed=1.77 * u.m / u.s
    )
    with pytest.raises(InputError, match=r"falls at 9.8.* [0-9.]+e\+04 times the gravity given \(0.00015 m/s2 of ryugu\)"):
        invert(record, at_ryugu, model, seed=1)  # beyond a factor 3: the record's units or the body are wrong
    heavier = build_scene(catalog, probe="okubo2022_sphere", regolith="wet", gravity=14.7 * u.m / u.s**2,
                          contact_speed=1.77 * u.m / u.s)
    warned = invert(record, heavier, model, seed=1).warnings  # within it: a warning with both values
    assert any("falls at 9.8" in w and "gravity given is 14.7" in w for w in warned)


def test_noise_that_hides_the_free_fall_gives_no_warning(catalog, model):
    """3 ms of free fall at 1 g is 44 um, under 30 um noise: the record cannot tell the gravity, so it says nothing."""
    scene, record = _lab_record(catalog, model, pre_contact=0.003, noise=3e-5)
    fall = free_fall(record, 0.0)
    assert fall.stderr > 1.0
    at_ryugu = build_scene(
        catalog, probe="okubo2022_sphere", regolith="wet", body="ryugu", contact_speed=1.77 * u.m / u.s
    )
    assert not [w for w in invert(record, at_ryugu, model, seed=1).warnings if "falls at" in w]


def test_inversion_needs_the_probe_and_the_gravity(catalog):
    for options, missing in ((dict(body="ryugu"), "probe"), (dict(probe="mascot"), "gravity")):
        with pytest.raises(InputError, match=f"the {missing} is required"):
            build_scene(catalog, **options, strength_known=False, defaults=False)
    build_scene(
        catalog, mass=1 * u.kg, diameter=0.1 * u.m, gravity=1 * u.m / u.s**2, regolith="wet", contact_speed=1 * u.m / u.s,
        defaults=False,
    )


@pytest.mark.parametrize("fmt", ["csv", "parquet", "ecsv"])
def test_a_streamed_trade_writes_every_row_and_keeps_the_first(catalog, model, tmp_path, fmt):
    options = dict(probe="mascot,philae", body="ryugu", regolith="ryugu,moon", speed="log:0.01:1:60", samples=8)
    grid = build_grid(catalog, load_study(catalog, **options))
    whole = run_trade(grid, model, chunk_size=7).table
    out = tmp_path / f"t.{fmt}"
    streamed = run_trade(grid, model, chunk_size=7, out=out)
    assert streamed.streamed and streamed.rows == len(whole) == 240 and len(streamed.table) == REPORT_ROWS
    counts = {flag: int(whole[flag].sum()) for flag in streamed.flag_counts if flag != "model_limited"}
    assert streamed.flag_counts == counts | {"model_limited": int((whole["model_robustness"] == "limited").sum())}
    if fmt == "csv":
        written = pd.read_csv(out)
    elif fmt == "parquet":
        written = pd.read_parquet(out)
    else:
        from astropy.table import Table

        written = Table.read(out, format="ascii.ecsv").to_pandas()
    column = "z_max_p95 [m]" if fmt != "ecsv" else "z_max_p95"
    np.testing.assert_array_equal(written[column].to_numpy(), whole["z_max_p95 [m]"].to_numpy())
    with pytest.raises(InputError, match="wide layout needs the whole table"):
        streamed.wide()


def test_a_trade_too_large_is_refused_before_any_work(catalog, model):
    grid = build_grid(catalog, load_study(catalog, probe="mascot", speed="0.01:1:3000000"))
    assert trade_size(grid, in_memory=True).memory > 2 * 2**30 > trade_size(grid, in_memory=False).memory
    with pytest.raises(InputError, match=r"too large: 3,000,000 rows.*write CSV or Parquet"):
        run_trade(grid, model)
    with pytest.raises(InputError, match="1e\\+06 evaluations"):
        run_trade(grid, model, out="unused.csv", max_evaluations=1e6)


def test_outputs_are_refused_before_the_work(tmp_path, capsys, monkeypatch):
    """calibrate checks --out before its fit (which takes seconds): the fit is never called."""
    import touchdown.api._calibrate as job
    from touchdown.cli import main

    def no_fit(*args, **kwargs):
        raise AssertionError("the fit ran before the output was checked")

    monkeypatch.setattr(job, "_calibrate", no_fit)  # the fit the API function (which the command calls) runs
    existing = tmp_path / "model.toml"
    existing.write_text("keep")
    assert main(["calibrate", "--out", str(existing)]) == 1
    assert "exists: give --force" in capsys.readouterr().err and existing.read_text() == "keep"


def test_a_dask_scheduler_without_workers_times_out(monkeypatch):
    distributed = pytest.importorskip("distributed")
    from touchdown.workflows.trade import distributed as backend

    monkeypatch.setattr(backend, "CONNECT_TIMEOUT", 1.0)
    with distributed.LocalCluster(n_workers=0, processes=False, dashboard_address=None) as cluster:
        with pytest.raises(InputError, match="has no workers after 1 s"):
            backend.DaskExecutor(cluster.scheduler_address)
