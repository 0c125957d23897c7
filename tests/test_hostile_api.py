"""The hostile pass, third round (issue 26): the Python API fed what the command line would refuse, a bigger machine,
a full disk, a killed run, and the answers of `requirement` and `simulate` fed back through the tool.

Each API case is (function, positional arguments, keywords, a piece of the one InputError message it must raise).
``{name}`` in an argument is a file of hostile_files.py, as in test_hostile.py.
"""

import os
import re
import shutil
import signal
import subprocess
import sys
import time
import warnings

import astropy.units as u
import pytest
from hostile_files import write_files

import touchdown
from touchdown.cli import main
from touchdown.exceptions import TouchdownError

LAB = {"probe": "okubo2022_sphere", "regolith": "wet", "body": "earth_lab"}

API_CASES = [
    ("predict", (), {"mass": [1, 2], "diameter": 0.3}, "`mass`: one value is taken here, got an array of shape (2,)"),
    ("predict", (), {"mass": [1, 2] * u.kg, "diameter": 0.3}, "one value is taken here"),
    ("predict", (), {"mass": 1 + 2j, "diameter": 0.3}, "is complex"),
    ("predict", (), {"mass": "ten kg", "diameter": 0.3}, "is not a number followed by a unit"),
    ("predict", (), {"mass": object(), "diameter": 0.3}, "is not a number, a Quantity or a unit string"),
    ("predict", (), {"probe": 5}, "`probe` = 5 must be a catalogue name (a string)"),
    ("predict", (), {"body": ["ryugu"]}, "`body` = ['ryugu'] must be a catalogue name"),
    ("predict", (), {"samples": 2.5}, "`samples` must be a whole number >= 0, got 2.5"),
    ("predict", (), {"samples": True}, "`samples` must be a whole number"),
    ("predict", (), {"samples": 10, "seed": -1}, "`seed` must be >= 0, got -1"),
    ("predict", (), {"catalogs": "my.ecsv"}, "my.ecsv: no such file"),
    ("predict", (), {"catalogs": [5]}, "a catalogue is a file path"),
    ("trade", (5,), {}, "trade option probe = 5 must be a string or a list"),
    ("trade", ("mascot",), {"samples": 2.5}, "trade option samples = 2.5 must be an integer"),
    ("trade", ("mascot",), {"max_memory": "1 MB"}, "raise them with `max_evaluations` and `max_memory`"),
    ("trade", ("mascot",), {"max_evaluations": 0}, "`max_evaluations` must be a positive limit"),
    ("trade", ("mascot",), {"max_depth": "21.2 cm", "percentile": 95}, "give `samples`"),
    ("invert", (12345,), LAB, "a telemetry record is a file path or a Record, got 12345"),
    ("invert", ("{good.csv}",), LAB | {"seed": -1}, "`seed` must be >= 0"),
    ("invert", ("{good.csv}",), LAB | {"bootstrap": 2.5}, "`bootstrap` must be a whole number"),
    ("invert", ("{good.csv}",), LAB | {"impact_speed": [1, 2]}, "`impact_speed`: one value is taken here"),
    ("invert", ("{ragged.csv}",), LAB, "not a table of the header's columns"),
    ("invert", ("{lie_ms.csv}",), LAB, "times the gravity given"),
    ("invert", ("{lie_mm.csv}",), LAB, "times the gravity given"),
    ("invert", ("{good.csv}",), {"probe": "mascot", "body": "ryugu"}, "check the record's units"),
    ("invert", ("{good.csv}",), LAB | {"model": "{model_exponent_missing.toml}"}, "the exponent gravity model needs"),
    ("simulate", ("mascot",), {}, "simulate records a Prediction (from predict), got 'mascot'"),
]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    return write_files(tmp_path_factory.mktemp("hostile_api"))


def _filled(value, names):
    if isinstance(value, str):
        return re.sub(r"\{([^}]+)\}", lambda m: names[m.group(1)], value)
    if isinstance(value, dict):
        return {key: _filled(item, names) for key, item in value.items()}
    return value


@pytest.mark.parametrize(("function", "args", "kwargs", "message"), API_CASES,
                         ids=[f"{c[0]}-{i}" for i, c in enumerate(API_CASES)])
def test_api_hostile(files, function, args, kwargs, message):
    """The API raises the library's own error (an InputError or a CatalogError: a TouchdownError) with a message that
    names the argument, never a TypeError, an AttributeError or numpy's own error, and never coerces silently."""
    names = {name: str(path) for name, path in files.items()}
    args, kwargs = [_filled(a, names) for a in args], _filled(kwargs, names)
    with warnings.catch_warnings(), pytest.raises(TouchdownError) as raised:
        warnings.simplefilter("ignore")
        getattr(touchdown, function)(*args, **kwargs)
    assert message in str(raised.value)


def test_a_user_catalogue_that_replaces_a_shipped_entry_says_so(files):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = touchdown.predict(catalogs=files["catalog_ryugu.ecsv"])
        table = touchdown.trade("mascot", catalogs=[files["catalog_ryugu.ecsv"]])
    note = f"body ryugu: the entry of {files['catalog_ryugu.ecsv']}, which replaces the shipped one"
    assert note in result.warnings and note in table.notes
    assert result.scene.gravity == 2e-4


def test_the_readme_trade_runs_with_one_worker_per_core_on_16_cores(monkeypatch, capsys):
    """The memory estimate counts the chunks a trade has, not the workers it could feed: the README's trade (and a
    one-row trade) runs with the default workers on a 16-core machine."""
    monkeypatch.setattr(os, "cpu_count", lambda: 16)
    argv = ["trade", "--probe", "mascot,philae", "--body", "ryugu,bennu", "--speed", "log:1 cm/s:1 m/s:9",
            "--max-depth", "15 cm", "--samples", "200"]
    assert main(argv) == 0, capsys.readouterr().err
    assert main(["trade", "--probe", "mascot"]) == 0, capsys.readouterr().err
    assert main(["trade", "--probe", "mascot", "--workers", "64"]) == 0, capsys.readouterr().err


def test_trade_memory_does_not_grow_with_idle_workers():
    from touchdown.catalogue import load_catalog
    from touchdown.workflows.trade.run import trade_size
    from touchdown.workflows.trade.study import build_grid
    from touchdown.workflows.trade.study_file import load_study

    catalog = load_catalog()
    grid = build_grid(catalog, load_study(catalog, probe="mascot"))
    one, many = (trade_size(grid, in_memory=True, workers=w) for w in (1, 64))
    assert many.memory == one.memory
    big = build_grid(catalog, load_study(catalog, probe="mascot", speed="0.01:1:2000000 m/s"))
    assert trade_size(big, in_memory=False, workers=16).memory > trade_size(big, in_memory=False, workers=1).memory


def test_a_table_larger_than_the_free_disk_is_refused_before_any_work(tmp_path, monkeypatch, capsys):
    usage = shutil.disk_usage(tmp_path)
    monkeypatch.setattr(shutil, "disk_usage", lambda path: usage._replace(free=10_000))
    out = tmp_path / "t.csv"
    assert main(["trade", "--probe", "mascot", "--speed", "0.01:1:100 m/s", "--out", str(out)]) == 1
    assert "GB free" in capsys.readouterr().err and not list(tmp_path.iterdir())


def test_sigterm_during_a_write_leaves_no_partial_file(tmp_path):
    """SIGTERM, like Ctrl-C, removes the temporary file of a write in progress and keeps the previous file."""
    out = tmp_path / "t.csv"
    out.write_text("keep me")
    command = [sys.executable, "-c", "from touchdown.cli import run; run()", "trade", "--probe", "all", "--body",
               "ryugu", "--regolith", "all", "--speed", "0.01:1:20000 m/s", "--out", str(out), "--force"]
    process = subprocess.Popen(command, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not list(tmp_path.glob(".t.csv.*.part")) and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.05)
    assert process.poll() is None, "the trade ended before its write could be interrupted"
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 128 + signal.SIGTERM and "terminated" in err
    assert out.read_text() == "keep me" and not list(tmp_path.glob("*.part"))


def test_the_rate_requirement_names_succeeds_when_given_back():
    """The rate `requirement` says is needed reaches the target when it is the sensor's rate, with the free fall
    held as the report's note says (the default frames of another rate are another free fall: the note)."""
    from touchdown.catalogue import load_catalog
    from touchdown.physics import load_model
    from touchdown.workflows import build_scene
    from touchdown.workflows.invert.identifiability import Sensor
    from touchdown.workflows.invert.requirement import requirement

    scene = build_scene(load_catalog(), **LAB, contact_speed="1.77 m/s")
    model = load_model()
    target = 45.5  # the model alone leaves 44.5 here
    for rate in (520.0, 600.0, 1000.0):
        asked = requirement(scene, model, Sensor("camera", rate, 30e-6), target)
        assert asked.rate_needed is not None and asked.factor > target
        assert any("not monotonic" in note for note in asked.notes)
        held = Sensor("camera", asked.rate_needed, 30e-6, pre_contact=asked.sensor.free_fall)
        assert requirement(scene, model, held, target).factor <= target


def test_a_noise_free_acceleration_record_is_written_and_read_back(tmp_path, capsys):
    """A clean (noise-free) record is no error, and its flat free fall and rest are not taken for clipping."""
    out = tmp_path / "c.csv"
    argv = ["simulate", "--probe", "okubo2022_sphere", "--regolith", "wet", "--quantity", "acceleration", "--speed",
            "1.77 m/s", "--rate", "20 kHz", "--pre-contact", "3 ms", "--out", str(out)]
    assert main(argv) == 0, capsys.readouterr().err
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = touchdown.invert(out, **LAB, impact_speed="1.77 m/s")
    assert not any("clipped" in w for w in result.warnings)
    assert result.strength.low95 < 5.5e3 < result.strength.high95


def test_the_api_is_discoverable_and_typed():
    """Completion finds the API (``dir(touchdown)``) and the package says it is typed (PEP 561)."""
    from pathlib import Path

    assert {"predict", "invert", "invert_joint", "requirement", "simulate", "trade", "dem"} <= set(dir(touchdown))
    assert (Path(touchdown.__file__).parent / "py.typed").exists()
    with pytest.raises(AttributeError, match="no attribute 'predikt'"):
        touchdown.predikt  # noqa: B018


def test_api_warnings_point_at_the_callers_line():
    from touchdown.exceptions import AssumedValueWarning

    with pytest.warns(AssumedValueWarning) as caught:
        touchdown.predict(probe="mascot", speed="0.2 m/s")
    assert caught[0].filename == __file__
