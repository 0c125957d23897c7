"""The command line: exit codes (0 ok, 2 usage, 1 data/physics), one clear line on stderr, no traceback."""

import importlib
import json

import pytest

from touchdown.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_version(capsys):
    code, out, _ = run(capsys, "--version")
    assert code == 0 and out.startswith("touchdown ")


def test_default_predict(capsys):
    code, out, err = run(capsys, "predict")
    assert code == 0 and "z_max" in out and "mascot on ryugu" in out and err == ""


def test_predict_json(capsys):
    code, out, _ = run(
        capsys, "predict", "--probe", "philae", "--speed", "0.8 m/s", "--samples", "50", "--seed", "2", "--json"
    )
    assert code == 0 and json.loads(out)["inputs"]["contact_speed"] == {"value": 0.8, "unit": "m / s"}


def test_predict_plot_and_trajectory(capsys, tmp_path):
    import pandas as pd

    path, table = tmp_path / "scene.png", tmp_path / "path.csv"
    code, _, _ = run(capsys, "predict", "--plot", str(path), "--trajectory", str(table))
    assert code == 0 and path.stat().st_size > 1000
    frame = pd.read_csv(table)
    assert list(frame.columns) == ["time [s]", "depth [m]", "velocity [m / s]", "acceleration [m / s2]"]
    assert frame["velocity [m / s]"].iloc[0] == pytest.approx(0.11) and frame["velocity [m / s]"].iloc[-1] == 0


@pytest.mark.parametrize(
    "argv, code, message",
    [
        (["predict", "--speed", "3 kg"], 2, "is not a speed"),
        (["predict", "--gravity", "fast"], 2, "not a number"),
        (["predict", "--speed", "1 parsec/fortnight2"], 2, "is not a speed"),
        (["predict", "--speed", "2 furlongz"], 2, "unknown unit"),
        (["predict", "--no-such-option"], 2, "No such option"),
        (["catalog", "list", "planets"], 2, "not one of"),
        (["predict", "--mass", "-3 kg", "--diameter", "0.3"], 1, "mass must be > 0"),
        (["predict", "--speed", "-1"], 1, "contact_speed must be >= 0"),
        (["predict", "--friction", "0"], 1, "friction must be > 0"),
        (["predict", "--gravity", "nan"], 1, "gravity is NaN"),
        (["predict", "--probe", "mascott"], 1, "closest: mascot"),
        (["predict", "--probe", "okubo2022_sphere"], 1, "give --speed"),
        (["catalog", "show", "nothing_like_it"], 1, "in no catalogue"),
        (["catalog", "validate", "/no/such/file.ecsv"], 1, "no such file"),
    ],
)
def test_errors_exit_codes_and_messages(capsys, argv, code, message):
    got, out, err = run(capsys, *argv)
    assert got == code
    assert message in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_debug_shows_traceback(capsys):
    code, _, err = run(capsys, "--debug", "predict", "--speed", "-1")
    assert code == 1 and "Traceback" in err


def test_quantity_forms(capsys):
    for speed in ("0.11 m/s", "11 cm/s", "0.11", "0.396 km/h", "0.11m/s"):
        code, out, _ = run(capsys, "predict", "--speed", speed, "--json")
        assert code == 0 and json.loads(out)["inputs"]["contact_speed"]["value"] == pytest.approx(0.11)
    code, out, _ = run(capsys, "predict", "--gravity", "1e-5 g0", "--json")
    assert json.loads(out)["inputs"]["gravity"]["value"] == pytest.approx(9.80665e-5)


@pytest.mark.parametrize("kind", ["regolith", "bodies", "probes"])
def test_catalog_list_formats(capsys, kind):
    code, out, _ = run(capsys, "catalog", "list", kind)
    assert code == 0 and kind in out
    code, out, _ = run(capsys, "catalog", "list", kind, "--json")
    assert code == 0 and len(json.loads(out)[kind]) > 5
    code, out, _ = run(capsys, "catalog", "list", kind, "--csv")
    assert code == 0 and out.splitlines()[0].startswith("kind,name,display_name")


def test_catalog_list_flags_assumptions(capsys):
    _, out, _ = run(capsys, "catalog", "list", "regolith", "--csv")
    ryugu = next(line for line in out.splitlines() if ",ryugu," in line)
    assert "friction assumed" in ryugu


def test_catalog_show(capsys):
    code, out, _ = run(capsys, "catalog", "show", "ryugu")  # a body and a regolith: both are shown
    assert code == 0 and "regolith: Ryugu regolith analogue" in out and "bodies: 162173 Ryugu" in out
    code, out, _ = run(capsys, "catalog", "show", "philae", "--json")
    fields = {f["field"]: f for f in json.loads(out)["fields"]}
    assert fields["contact_diameter"]["placeholder"] is True
    assert fields["mass"]["value"] == {"value": 100.0, "unit": "kg"}


def test_catalog_validate(capsys, tmp_path):
    from touchdown._resources import catalog_dir

    code, out, _ = run(capsys, "catalog", "validate", str(catalog_dir() / "probes.ecsv"))
    assert code == 0 and "valid probes catalogue with 12 entries" in out
    bad = tmp_path / "bad.ecsv"
    bad.write_text((catalog_dir() / "probes.ecsv").read_text().replace("mascot ", "philae ", 1))
    code, _, err = run(capsys, "catalog", "validate", str(bad))
    assert code == 1 and "duplicate name 'philae'" in err


def test_a_command_starts_up_with_its_own_imports_only():
    """The CLI imports the module of the command it runs, not every command's (bench alone pulls in a second of
    workflows), and none for --version."""
    import subprocess
    import sys

    heavy = ("astropy", "numba", "pandas", "pyarrow", "matplotlib", "scipy")
    probe = (
        "import sys; from touchdown.cli.app import main; code = main({argv!r}); "
        "print(code, sorted(m for m in sys.modules if m.startswith('touchdown.cli.') or m in " + repr(heavy) + "))"
    )

    def loaded(argv):
        run = subprocess.run(
            [sys.executable, "-c", probe.format(argv=argv)], capture_output=True, text=True, check=True
        )
        return run.stdout.splitlines()[-1]

    catalog = loaded(["catalog", "list", "probes", "--csv"])
    assert catalog.startswith("0 ") and "touchdown.cli.catalog" in catalog and "touchdown.cli.bench" not in catalog
    version = loaded(["--version"])
    assert version.startswith("0 ") and "touchdown.cli.predict" not in version
    listing = loaded(["--help"])  # the commands are listed without importing any, nor the scientific stack
    assert listing.startswith("0 ") and not any(f"'{name}'" in listing for name in heavy) and "cli.predict" not in listing
    predicted = loaded(["predict"])  # a scene needs no tables and no figures
    assert "'pandas'" not in predicted and "'matplotlib'" not in predicted and "'pyarrow'" not in predicted


def test_the_top_level_help_lists_each_command_with_its_own_help():
    from typer.main import get_command

    from touchdown.cli.app import COMMANDS, app

    for name in COMMANDS:
        importlib.import_module(f"touchdown.cli.{name}")
    real = {name: command.help.split("\n")[0] for name, command in get_command(app).commands.items()}
    assert {name: real[name] for name in COMMANDS} == COMMANDS


def test_listing_the_commands_does_not_shadow_them(capsys):
    """The help lists placeholders of the commands it has not imported; in one process a command run after a usage
    error (which lists them) is still the command, not its placeholder."""
    assert main(["--no-such-option"]) == 2
    assert main(["predict", "--speed", "0.2 m/s"]) == 0 and "z_max" in capsys.readouterr().out
    assert main(["catalog", "show", "mascot"]) == 0 and "probes: MASCOT" in capsys.readouterr().out


def test_library_errors_name_parameters_and_the_cli_flags(capsys):
    """The library names a parameter (`contact_speed`); the command line says its flag (--speed)."""
    import touchdown
    from touchdown.exceptions import InputError

    with pytest.raises(InputError, match="give `contact_speed`: the probe has no nominal contact speed"):
        touchdown.predict(probe="okubo2022_sphere")
    code, _, err = run(capsys, "predict", "--probe", "okubo2022_sphere")
    assert code == 1 and "give --speed: the probe has no nominal contact speed" in err and "`" not in err


def test_the_command_line_reference_is_generated_from_every_command(tmp_path):
    """docs/cli_reference.py writes the site's CLI reference from the commands themselves (issue 25): every command
    and subcommand is in it with every option its --help lists, so it cannot drift."""
    import importlib.util
    from pathlib import Path

    path = Path(__file__).parents[1] / "docs" / "cli_reference.py"
    spec = importlib.util.spec_from_file_location("cli_reference", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    text = module.write(tmp_path / "cli.md").read_text()
    for heading in ("## `touchdown predict`", "## `touchdown trade`", "### `touchdown dem series`",
                    "### `touchdown catalog validate`"):
        assert heading in text
    trade = text.split("## `touchdown trade`")[1]
    assert "`--incidence-angle <str>`" in trade and "`--max-hop-time <str>`" in trade
    assert "`--depth <float>`" in text.split("### `touchdown dem series`")[1].split("## ")[0]
