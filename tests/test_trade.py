"""Trade studies: grid size and order, agreement with predict, Monte Carlo, chunking, envelope, and the command."""

import json
import warnings

import astropy.units as u
import numpy as np
import pandas as pd
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from touchdown.cli import main
from touchdown.exceptions import InputError
from touchdown.workflows import build_scene
from touchdown.workflows.predict import predict
from touchdown.workflows.trade.run import run_trade
from touchdown.workflows.trade.study import TradeStudy, build_grid
from touchdown.workflows.trade.study_file import load_study

#: The trade table and predict evaluate the same kernel on the same inputs: agreement to rounding.
SAME_KERNEL_RTOL = 1e-12
#: The envelope root is solved to 1e-10; the brute-force scan brackets it to its step.
SCAN_POINTS = 400


def trade(catalog, model, **options):
    return run_trade(build_grid(catalog, load_study(catalog, **options)), model)


def test_grid_size_and_order(catalog, model):
    result = trade(
        catalog,
        model,
        probe="mascot,philae",
        body="ryugu,bennu",
        regolith="ryugu,glass_beads,moon",
        speed="log:0.01:1:4 m/s",
        gravity_case="all",
    )
    table = result.table
    assert len(table) == 2 * 2 * 3 * 3 * 4
    keys = ["body", "gravity_case", "probe", "regolith"]
    assert list(dict.fromkeys(table["body"])) == ["ryugu", "bennu"]
    assert list(dict.fromkeys(table["gravity_case"])) == ["min", "nominal", "max"]
    first = table.iloc[:24]  # ryugu, min gravity: mascot then philae, each over the three regoliths and four speeds
    assert (first["body"] == "ryugu").all() and (first["gravity_case"] == "min").all()
    assert list(first["probe"].iloc[::12]) == ["mascot", "philae"]
    assert list(first["regolith"].iloc[:12:4]) == ["ryugu", "glass_beads", "moon"]
    np.testing.assert_allclose(first["contact_speed [m/s]"].iloc[:4], [0.01, 0.1 ** (4 / 3), 0.1 ** (2 / 3), 1.0])
    assert table.groupby(keys, observed=True).size().eq(4).all()
    bodies = catalog.bodies
    gravity = table.groupby(["body", "gravity_case"], observed=True)["gravity [m/s2]"].first()
    assert gravity["ryugu", "min"] == pytest.approx(bodies["ryugu"].gravity_min.si.value)
    assert gravity["bennu", "max"] == pytest.approx(bodies["bennu"].gravity_max.si.value)


def test_home_pairing_and_nominal_speeds(catalog, model):
    result = trade(catalog, model)
    table = result.table
    for probe, body in zip(table["probe"], table["body"], strict=True):
        assert catalog.probes[probe].body == body
    assert (table["regolith"].astype(str) == table["body"].astype(str)).all()
    speeds = {p: catalog.probes[p].contact_speed.quantity.si.value for p in table["probe"]}
    np.testing.assert_allclose(table["contact_speed [m/s]"], [speeds[p] for p in table["probe"]])
    assert any("okubo2022_sphere" in note and "no regolith analogue" in note for note in result.notes)
    assert "regolith ryugu: friction is an assumption" in result.notes  # as predict warns
    assert "probe philae: contact_diameter is a placeholder" in result.notes


def test_rows_match_predict(catalog, model):
    table = trade(catalog, model, probe="philae", body="comet_67p", regolith="comet_67p,moon", speed="0.3, 1 m/s").table
    for _, row in table.iterrows():
        scene = build_scene(
            catalog,
            probe="philae",
            body="comet_67p",
            regolith=row["regolith"],
            contact_speed=row["contact_speed [m/s]"] * u.m / u.s,
        )
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            single = predict(scene, model)
        for column, value in (
            ("d1 [m]", single.d1),
            ("k [kg/s2]", single.k),
            ("z_max [m]", single.z_max),
            ("t_stop [s]", single.t_stop),
            ("peak_deceleration [m/s2]", single.peak_deceleration),
        ):
            assert row[column] == pytest.approx(value.si.value, rel=SAME_KERNEL_RTOL)
        assert row["regime"] == single.strength_regime
        assert row["buried"] == (single.z_max.si.value > scene.diameter)
    assert (
        table["peak_force [N]"] == table["peak_deceleration [m/s2]"] * catalog.probes["philae"].mass.quantity.value
    ).all()


def test_energy_shares_close(catalog, model):
    table = trade(catalog, model, probe="mascot", body="ryugu", regolith="all", speed="log:0.01:2:5 m/s").table
    total = table["inertial_drag_share"] + table["depth_drag_share"]
    np.testing.assert_allclose(total, 1.0, rtol=1e-9)  # drag work = kinetic energy + gravity work


def test_drop_height(catalog, model):
    table = trade(
        catalog,
        model,
        probe="mascot",
        body="ryugu",
        regolith="ryugu",
        drop_height="0:40:5 m",
        separation_speed="2 cm/s",
    ).table
    g = catalog.bodies["ryugu"].gravity.quantity.si.value
    np.testing.assert_allclose(table["contact_speed [m/s]"], np.sqrt(0.02**2 + 2 * g * np.linspace(0, 40, 5)))
    assert "drop_height [m]" in table.columns


def test_monte_carlo_percentiles(catalog, model):
    options = dict(probe="mascot,philae", body="ryugu", regolith="ryugu,glass_beads", speed="log:0.02:2:6", samples=64)
    table = trade(catalog, model, **options, seed=3).table
    for name, unit in (("z_max", "m"), ("t_stop", "s"), ("peak_deceleration", "m/s2")):
        p5, p50, p95 = (table[f"{name}_p{q} [{unit}]"] for q in (5, 50, 95))
        assert ((p5 <= p50) & (p50 <= p95)).all()
        assert (p5 < p95).all()  # the spreads are real
    # common random numbers: on these groups and steps (a factor 2.5 each) the percentile grows with speed; it need
    # not everywhere (test_envelope holds the envelope where it does not)
    for _, rows in table.groupby(["probe", "regolith"], observed=True):
        assert np.all(np.diff(rows["z_max_p95 [m]"]) > 0)
    again = trade(catalog, model, **options, seed=3).table
    pd.testing.assert_frame_equal(table, again)
    other = trade(catalog, model, **options, seed=4).table
    assert not np.allclose(table["z_max_p95 [m]"], other["z_max_p95 [m]"])
    # a group draws the same values whatever else is in the study
    larger = trade(
        catalog,
        model,
        **{**options, "probe": "minerva_ii_1,mascot,philae", "regolith": "moon,ryugu,glass_beads"},
        seed=3,
    ).table
    keys = ["probe", "regolith", "contact_speed [m/s]"]
    pd.testing.assert_frame_equal(
        larger.set_index(keys)
        .loc[table.set_index(keys).index]
        .reset_index()[table.columns]
        .astype(table.dtypes.to_dict()),
        table,
        check_categorical=False,
    )


def test_chunks_and_threads_do_not_change_results(catalog, model):
    study = load_study(
        catalog, probe="mascot,philae", body="ryugu,bennu", regolith="home", speed="log:0.01:1:9", samples=20
    )
    grid = build_grid(catalog, study)
    reference = run_trade(grid, model).table
    calls = []
    for kwargs in ({"chunk_size": 1}, {"chunk_size": 7}, {"chunk_size": 5, "workers": 2}):
        table = run_trade(grid, model, progress=lambda done, total: calls.append((done, total)), **kwargs).table
        pd.testing.assert_frame_equal(table, reference)
    assert calls[-1] == (len(grid), len(grid)) and calls[0][0] < len(grid)


def test_dask_local_cluster_matches_serial(catalog, model):
    pytest.importorskip("distributed")
    study = load_study(catalog, probe="mascot", body="ryugu", regolith="ryugu,moon", speed="log:0.01:1:6", samples=10)
    grid = build_grid(catalog, study)
    serial = run_trade(grid, model).table
    distributed = run_trade(grid, model, chunk_size=4, workers=2, scheduler="local").table
    pd.testing.assert_frame_equal(distributed, serial)


def _scan_bracket(catalog, model, limit_name, limit, speeds, column, **options):
    table = trade(catalog, model, speed=list(speeds), **options).table
    ok = table[column].to_numpy() <= limit
    assert ok[0] and not ok[-1], "the scan must bracket the limit"
    last = np.flatnonzero(ok)[-1]
    assert ok[: last + 1].all()  # monotonic: once over, over
    return speeds[last], speeds[last + 1]


@pytest.mark.parametrize("samples", [0, 40])
def test_envelope_against_brute_force(catalog, model, samples):
    options = dict(probe="mascot", body="ryugu", regolith="glass_beads", samples=samples, seed=1)
    speeds = np.geomspace(1e-3, 10, SCAN_POINTS)
    depth_column = "z_max_p95 [m]" if samples else "z_max [m]"
    decel_column = "peak_deceleration_p95 [m/s2]" if samples else "peak_deceleration [m/s2]"
    low, high = _scan_bracket(catalog, model, "depth", 0.12, speeds, depth_column, **options)
    envelope = trade(catalog, model, speed="0.1", max_depth="12 cm", **options).envelope
    found = envelope["max_contact_speed [m/s]"].iloc[0]
    assert low <= found <= high and envelope["limited_by"].iloc[0] == "depth"
    assert envelope["z_max_at_limit [m]"].iloc[0] == pytest.approx(0.12, rel=1e-8)
    low, high = _scan_bracket(catalog, model, "deceleration", 3.0, speeds, decel_column, **options)
    decel_only = trade(catalog, model, speed="0.1", max_deceleration="3 m/s2", **options).envelope
    by_deceleration = decel_only["max_contact_speed [m/s]"].iloc[0]
    assert low <= by_deceleration <= high
    both = trade(catalog, model, speed="0.1", max_depth="12 cm", max_deceleration="3 m/s2", **options).envelope
    assert both["max_contact_speed [m/s]"].iloc[0] == pytest.approx(min(found, by_deceleration), rel=1e-12)
    assert both["limited_by"].iloc[0] == ("depth" if found < by_deceleration else "deceleration")


def test_envelope_edges(catalog, model):
    at_rest = trade(
        catalog, model, probe="philae", body="ryugu", regolith="bennu", speed="0.1", max_depth="1 mm"
    ).envelope
    assert at_rest["max_contact_speed [m/s]"].iloc[0] == 0 and "even at zero" in at_rest["status"].iloc[0]
    loose = trade(catalog, model, probe="mascot", body="ryugu", regolith="moon", speed="0.1", max_depth="1 km").envelope
    assert np.isinf(loose["max_contact_speed [m/s]"].iloc[0]) and "not reached" in loose["status"].iloc[0]
    heights = trade(
        catalog, model, probe="mascot", body="ryugu", regolith="glass_beads", drop_height="10 m", max_depth="12 cm"
    ).envelope
    height = heights["max_drop_height [m]"].iloc[0]
    speed = trade(catalog, model, probe="mascot", body="ryugu", regolith="glass_beads", speed="0.1", max_depth="12 cm")
    g = catalog.bodies["ryugu"].gravity.quantity.si.value
    assert np.sqrt(2 * g * height) == pytest.approx(speed.envelope["max_contact_speed [m/s]"].iloc[0], rel=1e-8)


def test_wide_layout(catalog, model):
    result = trade(catalog, model, probe="mascot,philae", body="ryugu", regolith="ryugu,moon", speed="0.1, 0.5 m/s")
    wide = result.wide("t_stop")
    assert wide.shape == (4, 4 + 2)
    assert list(wide.columns[-2:]) == ["t_stop [s] at contact_speed = 0.1 m/s", "t_stop [s] at contact_speed = 0.5 m/s"]
    long = result.table.set_index(["probe", "regolith", "contact_speed [m/s]"])["t_stop [s]"]
    assert wide.set_index(["probe", "regolith"]).loc[("mascot", "moon")].iloc[-1] == long["mascot", "moon", 0.5]
    with pytest.raises(InputError, match="cannot pivot 'regime'"):
        result.wide("regime")


def test_bad_studies(catalog):
    with pytest.raises(InputError, match="not both"):
        load_study(catalog, probe="mascot", speed="0.1", drop_height="1 m")
    with pytest.raises(InputError, match="gravity case"):
        load_study(catalog, probe="mascot", gravity_case="heavy")
    with pytest.raises(InputError, match="percentile"):
        load_study(catalog, probe="mascot", percentile=100)
    with pytest.raises(InputError, match="unknown trade option"):
        load_study(catalog, probes="mascot")
    with pytest.raises(InputError, match="no nominal contact speed"):
        build_grid(catalog, load_study(catalog, probe="okubo2022_sphere", body="ryugu", regolith="ryugu"))
    with pytest.raises(InputError, match="max_depth must be a positive"):
        TradeStudy(probes=("mascot",), max_depth=-1.0)


def test_trade_file(catalog, tmp_path):
    path = tmp_path / "study.toml"
    path.write_text(
        '[trade]\nprobe = ["mascot", "philae"]\nbody = "ryugu"\nspeed = "log:1 cm/s:1 m/s:5"\nsamples = 10\n'
    )
    study = load_study(catalog, path, samples=None, regolith="ryugu,moon")
    assert study.probes == ("mascot", "philae") and study.regoliths == ("ryugu", "moon") and study.samples == 10
    np.testing.assert_allclose(study.speeds, np.geomspace(0.01, 1, 5))
    assert load_study(catalog, path, samples=3).samples == 3  # options override the file
    path.write_text("speeds = 3\n")
    with pytest.raises(InputError, match="unknown key"):
        load_study(catalog, path)
    path.write_text("speed = [\n")
    with pytest.raises(InputError, match="not valid TOML"):
        load_study(catalog, path)
    path.write_text('probe = "mascot"\nspeed = "0.1"\n')  # the syntax the docs show, at the top level
    np.testing.assert_array_equal(load_study(catalog, path).speeds, [0.1])


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_cli_default_and_errors(capsys, tmp_path):
    code, out, err = run(capsys, "trade")
    assert code == 0 and "touchdown trade:" in out and "mascot" in out
    code, _, err = run(capsys, "trade", "--probe", "mascott")
    assert code == 1 and "closest: mascot" in err and "Traceback" not in err
    code, _, err = run(capsys, "trade", "--probe", "mascot", "--speed", "1:0:3 m/s")
    assert code == 1 and "below start" in err
    code, _, err = run(capsys, "trade", "--probe", "mascot", "--speed", "1 kg")
    assert code == 2 and "not a speed" in err
    code, _, err = run(capsys, "trade", "--probe", "mascot", "--drop-height", "-2 m")
    assert code == 1 and "drop height" in err
    code, _, err = run(capsys, "trade", "--probe", "mascot", "--speed", "0:1:0")
    assert code == 1 and "at least 1" in err
    code, _, err = run(capsys, "trade", "--probe", "mascot", "--layout", "tall")
    assert code == 2 and "--layout must be long or wide" in err


def test_cli_out_plot_and_json(capsys, tmp_path):
    out, plot = tmp_path / "t.csv", tmp_path / "t.png"
    args = [
        "trade",
        "--probe",
        "mascot,philae",
        "--body",
        "ryugu",
        "--regolith",
        "ryugu,moon",
        "--speed",
        "log:0.02:1:5 m/s",
        "--max-depth",
        "0.2 m",
        "--samples",
        "20",
    ]
    code, _, err = run(capsys, *args, "--out", str(out), "--plot", str(plot))
    assert code == 0 and "20 rows written" in err and plot.stat().st_size > 10_000
    assert len(pd.read_csv(out)) == 20 and len(pd.read_csv(tmp_path / "t_envelope.csv")) == 4
    code, _, err = run(capsys, *args, "--out", str(out))
    assert code == 1 and "--force" in err
    other = tmp_path / "u.csv"
    (tmp_path / "u_envelope.csv").write_text("keep")
    code, _, err = run(capsys, *args, "--out", str(other))
    assert code == 1 and "u_envelope.csv exists" in err and not other.exists()  # neither file written
    assert run(capsys, *args, "--out", str(out), "--force")[0] == 0
    code, text, _ = run(capsys, *args, "--json")
    data = json.loads(text)
    assert (
        data["table"]["units"]["z_max"] == "m"
        and len(data["table"]["rows"]) == 20
        and len(data["envelope"]["rows"]) == 4
    )
    code, text, _ = run(
        capsys,
        "trade",
        "--probe",
        "mascot,philae",
        "--body",
        "ryugu,bennu",
        "--regolith",
        "all",
        "--speed",
        "0.2",
        "--plot",
        str(plot),
        "--force",  # the figure of the first run is there: one rule for every output
        "--layout",
        "wide",
    )
    assert code == 0 and "z_max [m] at contact_speed = 0.2 m/s" in text and "bennu" in text
    assert plot.stat().st_size > 10_000  # heatmaps, a row per body


@settings(max_examples=25, derandomize=True, deadline=None)
@given(st.floats(0.09, 0.3), st.floats(1.05, 3.0), st.sampled_from(["glass_beads", "moon", "ryugu", "S650C02h"]))
def test_envelope_grows_with_the_limit(catalog, model, depth, factor, regolith):
    """A looser depth limit never allows a slower contact; at a solved envelope the depth equals the limit."""
    options = dict(probe="mascot", body="ryugu", regolith=regolith, speed="0.1")
    tight = trade(catalog, model, max_depth=depth, **options).envelope.iloc[0]
    loose = trade(catalog, model, max_depth=depth * factor, **options).envelope.iloc[0]
    assert loose["max_contact_speed [m/s]"] >= tight["max_contact_speed [m/s]"]
    for row, limit in ((tight, depth), (loose, depth * factor)):
        if row["status"] == "solved":
            assert row["z_max_at_limit [m]"] == pytest.approx(limit, rel=1e-8)
        elif row["max_contact_speed [m/s]"] == 0:
            assert row["z_max_at_limit [m]"] > limit  # sinks past the limit under its own weight
