"""Batch prediction from a scenario CSV: units in headers, bad rows reported and flagged, others computed."""

import io

import pandas as pd
import pytest

from touchdown.cli import main
from touchdown.exceptions import InputError
from touchdown.workflows import build_scene
from touchdown.workflows.predict import predict, predict_scenarios

CSV = """name,mass [g],gravity [m/s2],speed [cm/s],diameter [mm],friction,bulk_density [g/cm3],grain_strength [kPa]
lab,1.126,9.8,120,12.7,0.45,1.5,1.5e5
ast,10000,1.5e-4,11,325,0.7,0.7,240
bad,-1,9.8,120,12.7,0.45,1.5,abc
"""


def _frame(text):
    return pd.read_csv(io.StringIO(text), dtype=str, keep_default_na=False)


def test_rows_match_single_predictions(catalog, model):
    result = predict_scenarios(_frame(CSV), model)
    scene = build_scene(catalog, probe="mascot", regolith="ryugu")
    single = predict(scene, model)
    row = result.table.iloc[1]
    assert row["z_max [m]"] == pytest.approx(single.z_max.value, rel=1e-12)
    assert row["t_stop [s]"] == pytest.approx(single.t_stop.value, rel=1e-12)
    assert row["regime"] == "rigid"


def test_bad_row_is_reported_with_row_and_column_and_others_computed(model):
    result = predict_scenarios(_frame(CSV), model)
    assert [(p.row, p.column) for p in result.problems] == [(3, "mass [g]"), (3, "grain_strength [kPa]")]
    assert result.table["regime"].tolist()[2] == "invalid input"
    assert "row 3, column 'mass [g]'" in result.table["warnings"].iloc[2]
    assert result.table["z_max [m]"].notna().tolist() == [True, True, False]


def test_given_d1_and_k(model):
    text = "mass [kg],gravity [m/s2],speed [m/s],d1 [mm],k [kg/s2]\n1.126e-3,9.8,1.33,2.77,3.35\n"
    table = predict_scenarios(_frame(text), model).table
    assert table["z_max [m]"].iloc[0] == pytest.approx(6.33e-3, rel=0.1)  # Table 2, glass beads at 1.33 m/s
    assert table["regime"].iloc[0] == "given d1 and k"


@pytest.mark.parametrize(
    "text, message",
    [
        ("mass [kg],speed [m/s]\n1,1\n", "missing column"),
        ("mass [kg],gravity [m],speed [m/s],d1 [m],k [kg/s2]\n1,1,1,1,1\n", "not convertible"),
        ("mass [kg],gravity [m/s2],speed [zorks],d1 [m],k [kg/s2]\n1,1,1,1,1\n", "unknown unit"),
    ],
)
def test_bad_tables_are_errors(model, text, message):
    with pytest.raises(InputError, match=message):
        predict_scenarios(_frame(text), model)


def test_cli_batch_writes_csv(tmp_path, capsys):
    source = tmp_path / "in.csv"
    source.write_text(CSV)
    target = tmp_path / "out.csv"
    assert main(["predict", "--scenarios", str(source), "--out", str(target)]) == 0
    err = capsys.readouterr().err
    assert "row 3, column 'mass [g]'" in err
    table = pd.read_csv(target)
    assert list(table.columns[-16:]) == [
        "d1 [m]",
        "k [kg/s2]",
        "k_over_ks",
        "pi_prime",
        "froude",
        "z_max [m]",
        "t_stop [s]",
        "peak_deceleration [m/s2]",
        "regime",
        "flow_regime",
        "never_stops",
        "buried",
        "below_seed_depth",
        "outside_domain",
        "extrapolated_froude",
        "warnings",
    ]
    computed = table[table["regime"] != "invalid input"]
    assert set(computed["regime"]) <= {"fracture", "rigid"} and set(computed["flow_regime"]) <= {"inertial", "quasi-static"}
    assert main(["predict", "--scenarios", str(tmp_path / "none.csv")]) == 1
    assert "none.csv: no such file" in capsys.readouterr().err


def test_batch_flags_and_regimes_agree_with_predict(catalog, model):
    """The batch, predict and trade share one row evaluation: the batch's regime, flow regime and domain flag for a
    scene outside the calibrated domain are predict's, and a value beyond the representable range is a bad cell."""
    frame = pd.DataFrame(
        {
            "mass [kg]": ["10", "1e300"],
            "gravity [m/s2]": ["1.5e-4", "1.5e-4"],
            "speed [m/s]": ["0.11", "0.11"],
            "diameter [m]": ["0.325", "0.325"],
            "friction": ["0.7", "0.7"],
            "bulk_density [kg/m3]": ["700", "700"],
            "grain_strength [Pa]": ["2.4e5", "2.4e5"],
        }
    )
    result = predict_scenarios(frame, model)
    first = result.table.iloc[0]
    scene = build_scene(catalog, mass=10, diameter=0.325, gravity=1.5e-4, contact_speed=0.11, friction=0.7,
                        bulk_density=700, grain_strength=2.4e5)
    single = predict(scene, model)
    assert first["regime"] == single.strength_regime and first["flow_regime"] == single.flow_regime
    assert bool(first["outside_domain"]) == any("far outside the calibrated range" in w for w in single.warnings)
    assert bool(first["extrapolated_froude"]) == any("Froude number" in w for w in single.warnings)
    assert first["pi_prime"] == pytest.approx(single.pi_prime.value, rel=1e-12)
    assert result.table.iloc[1]["regime"] == "invalid input"
    assert [(p.row, p.column) for p in result.problems] == [(2, "mass [kg]")] and "1e-06 to 1e+07 kg" in str(
        result.problems[0]
    )


def test_bulk_strength_column_matches_single_predictions(catalog, model):
    """A bulk_strength column under the bulk-strength model gives each row what predict gives that scene; under
    another model the column is refused (it would be silently ignored), and the bulk model without it is an error."""
    bulk_model = model.with_bulk_resistance()
    text = CSV.replace("grain_strength [kPa]\n", "grain_strength [kPa],bulk_strength [Pa]\n", 1)
    text = text.replace("1.5e5\n", "1.5e5,0\n").replace(",240\n", ",240,100\n").replace(",abc\n", ",abc,1\n")
    result = predict_scenarios(_frame(text), bulk_model)
    scene = build_scene(catalog, probe="mascot", regolith="ryugu", bulk_strength="100 Pa")
    single = predict(scene, bulk_model)
    assert result.table.iloc[1]["z_max [m]"] == pytest.approx(single.z_max.value, rel=1e-12)
    lab = predict_scenarios(_frame(CSV), model).table.iloc[0]
    assert result.table.iloc[0]["z_max [m]"] == lab["z_max [m]"]  # p_b = 0 is the seed's law
    with pytest.raises(InputError, match="applies to the bulk-strength gravity model only"):
        predict_scenarios(_frame(text), model)
    with pytest.raises(InputError, match="needs the columns 'bulk_strength"):
        predict_scenarios(_frame(CSV), bulk_model)


def test_a_model_file_may_choose_the_bulk_strength_model(tmp_path):
    from touchdown._resources import catalog_dir
    from touchdown.physics import load_model
    from touchdown.physics.constants import DEFAULT_MODEL

    text = (catalog_dir() / "models" / DEFAULT_MODEL).read_text()
    path = tmp_path / "bulk.toml"
    path.write_text(text.replace('[model]\n', '[model]\ngravity_model = "bulk-strength"\n', 1))
    assert load_model(path).gravity_model == "bulk-strength"
    path.write_text(text.replace('[model]\n', '[model]\ngravity_model = "cohesive"\n', 1))
    with pytest.raises(InputError, match="must be lithostatic, exponent, bulk-strength or froude"):
        load_model(path)


NAMED = """probe,body,regolith,speed [cm/s],mass [kg]
mascot,,,,
philae,ryugu,,100,50
nope,,,10,
,,,10,
mascot,,glass_beads,,
"""


def test_rows_may_name_catalogue_entries_like_the_command_line(catalog, model):
    """A row naming a probe, body or regolith is the scene `touchdown predict --probe ...` would build, its own
    cells overriding the catalogue's; the values it took are written into the table."""
    result = predict_scenarios(_frame(NAMED), model, catalog=catalog)
    table = result.table
    cases = {0: {"probe": "mascot"}, 1: {"probe": "philae", "body": "ryugu", "contact_speed": "1 m/s", "mass": 50},
             4: {"probe": "mascot", "regolith": "glass_beads"}}
    for i, request in cases.items():
        single = predict(build_scene(catalog, **request), model)
        assert table["z_max [m]"].iloc[i] == pytest.approx(single.z_max.value, rel=1e-12)
        assert table["t_stop [s]"].iloc[i] == pytest.approx(single.t_stop.value, rel=1e-12)
    assert float(table["gravity [m/s2]"].iloc[1]) == pytest.approx(catalog.get("bodies", "ryugu").gravity.quantity.si.value)
    assert float(table["speed [cm/s]"].iloc[0]) == pytest.approx(11.0)  # MASCOT's nominal, in the column's unit
    rows = {p.row: p for p in result.problems}
    assert rows[3].column == "probe" and "unknown probe 'nope'" in rows[3].message
    assert "empty (give a value, or name a probe" in rows[4].message
    assert table["regime"].tolist()[2:4] == ["invalid input"] * 2
    assert "exceeds the regolith layer thickness" in table["warnings"].iloc[4]  # as predict warns


def test_a_bad_cell_beside_a_name_stays_a_bad_cell(catalog, model):
    """Only an empty cell is the catalogue's: a cell that is not a number is reported, not quietly replaced."""
    result = predict_scenarios(_frame("probe,mass [kg]\nmascot,ten\n"), model, catalog=catalog)
    assert [(p.row, p.column) for p in result.problems] == [(1, "mass [kg]")]
    assert result.table["regime"].iloc[0] == "invalid input"


def test_named_rows_need_a_catalogue(model):
    with pytest.raises(InputError, match="name catalogue entries"):
        predict_scenarios(_frame(NAMED), model)


def test_cli_batch_names_a_probe(tmp_path, capsys):
    source = tmp_path / "named.csv"
    source.write_text("probe,speed [m/s]\nphilae,1\nminerva_ii_1,\n")
    assert main(["predict", "--scenarios", str(source)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("probe,speed [m/s],mass [kg]") and len(lines) == 3


def test_named_rows_carry_the_catalogues_notes(catalog, model):
    table = predict_scenarios(_frame("probe,speed [m/s]\nmascot,0.1\n"), model, catalog=catalog).table
    assert "regolith ryugu: friction is an assumption" in table["warnings"].iloc[0]
