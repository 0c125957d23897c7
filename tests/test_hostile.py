"""The hostile pass of issue 12 kept as a table: every command fed bad, extreme and conflicting input.

Each case is (command line, expected exit code, a piece of the one-line message on stderr, or of the output on
success). Every case must also: raise no traceback (main returns), print only finite numbers, leave no temporary
file, and leave the files that existed before untouched. ``{name}`` in a command line is a file of hostile_files.py.
"""

import re

import pytest
from hostile_files import write_files

from touchdown.cli import main

GOOD = "{good.csv}"
LAB = ["--probe", "okubo2022_sphere", "--regolith", "wet", "--body", "earth_lab"]

CASES = [
    # --- predict: extreme and unphysical scenes
    (["predict", "--mass", "1e300 kg", "--diameter", "0.3 m", "--body", "ryugu", "--speed", "0.1"], 1, "mass = 1e+300"),
    (["predict", "--diameter", "1e-300 m", "--mass", "10", "--body", "ryugu", "--speed", "0.1"], 1, "diameter = 1e-300"),
    (["predict", "--speed", "1e300"], 1, "contact_speed = 1e+300"),
    (["predict", "--speed", "1e5 m/s"], 1, "outside the range the model's numerics represent"),
    (["predict", "--speed", "inf"], 1, "contact_speed is infinite"),
    (["predict", "--speed", "nan"], 1, "contact_speed is NaN"),
    (["predict", "--speed", "-0.1 m/s"], 1, "contact_speed must be >= 0"),
    (["predict", "--speed", "0"], 0, "z_max"),
    (["predict", "--speed", "1e4 m/s"], 0, "z_max"),
    (["predict", "--gravity", "0"], 1, "gravity must be > 0"),
    (["predict", "--gravity", "1e-300 m/s2"], 1, "gravity = 1e-300"),
    (["predict", "--gravity", "1e9 m/s2"], 1, "gravity = 1e+09"),
    (["predict", "--gravity", "-9.8"], 1, "gravity must be > 0"),
    (["predict", "--mass", "0 kg", "--diameter", "0.3"], 1, "mass must be > 0"),
    (["predict", "--mass", "10"], 1, "give --probe (a catalogue name), or both --mass and --diameter"),
    (["predict", "--friction", "1e300"], 1, "friction = 1e+300"),
    (["predict", "--friction", "-1"], 1, "friction must be > 0"),
    (["predict", "--bulk-density", "1e-300 kg/m3"], 1, "bulk_density = 1e-300"),
    (["predict", "--bulk-density", "0"], 1, "bulk_density must be > 0"),
    (["predict", "--grain-strength", "1e300 Pa"], 1, "grain_strength = 1e+300"),
    (["predict", "--grain-strength", "0 Pa"], 1, "grain_strength must be > 0"),
    (["predict", "--grain-strength", "5 m/s"], 2, "is not a pressure"),
    (["predict", "--d1", "1e300 m", "--k", "1"], 1, "d1 = 1e+300"),
    (["predict", "--d1", "inf", "--k", "10"], 0, "no inertial drag"),
    (["predict", "--gravity-model", "exponent"], 1, "needs --gravity-exponent"),
    (["predict", "--gravity-model", "lithostatic", "--gravity-exponent", "0"], 1, "applies to the exponent gravity model"),
    (["predict", "--gravity-exponent", "1.5"], 1, "between 0 and 1"),
    (["predict", "--gravity-exponent", "nan"], 1, "between 0 and 1"),
    (["predict", "--gravity-model", "bulk"], 1, "is not one of lithostatic, exponent, bulk-strength"),
    (["predict", "--gravity-model", "bulk-strength"], 1, "needs the regolith's --bulk-strength"),  # ryugu has none
    (["predict", "--gravity-model", "bulk-strength", "--gravity-exponent", "0"], 1, "applies to the exponent gravity"),
    (["predict", "--gravity-model", "exponent", "--gravity-exponent", "0", "--bulk-strength", "1"], 1, "applies to the bulk"),
    (["predict", "--bulk-strength", "-1 Pa"], 1, "bulk_strength must be >= 0"),
    (["predict", "--bulk-strength", "1e11 Pa"], 1, "bulk_strength = 1e+11"),
    (["predict", "--bulk-strength", "nan"], 1, "bulk_strength is NaN"),
    (["predict", "--bulk-strength", "1 m"], 2, "is not a pressure"),
    (["predict", "--bulk-strength", "0 Pa"], 0, "p_b = 0 Pa"),
    (["predict", "--bulk-strength", "1e10 Pa"], 0, "p_b = 1e+10 Pa"),
    (["predict", "--probe", "philae", "--gravity-model", "bulk-strength"], 0, "p_b = 1000 Pa"),
    (["predict", "--gravity-exponent", "0"], 0, "k ~ g^0"),
    (["predict", "--d1", "0.01", "--k", "0"], 0, "never"),
    (["predict", "--until", "-1 s"], 1, "--until must be a time since contact >= 0"),
    (["predict", "--until", "nan"], 1, "must be a time since contact >= 0"),
    (["predict", "--until", "3 m"], 2, "is not a time"),
    (["predict", "--until", "0"], 0, "speed 0.11 m/s"),  # the contact itself
    (["predict", "--until", "1e300"], 0, "at rest: the probe stopped before"),
    (["predict", "--until", "inf"], 0, "at rest: the probe stopped before"),
    (["predict", "--until", "1 s", "--d1", "0.01", "--k", "0"], 1, "never stops (k = 0)"),
    (["predict", "--until", "1 s", "--scenarios", "missing.csv"], 2, "--until cannot be used with --scenarios"),
    (["predict", "--restitution", "1"], 1, "must be >= 0 and < 1"),
    (["predict", "--restitution", "-0.2"], 1, "must be >= 0 and < 1"),
    (["predict", "--restitution", "nan"], 1, "must be >= 0 and < 1"),
    (["predict", "--restitution", "0.5 +- inf"], 1, "spread must be finite"),
    (["predict", "--restitution", "bouncy"], 1, "not a number nor a case of the restitution catalogue"),
    (["predict", "--restitution", "brisset2018"], 1, "gives no e_n"),
    (["predict", "--hops"], 2, "--hops lists the contacts of a rebound: give --restitution"),
    (["predict", "--restitution", "0.3", "--scenarios", "missing.csv"], 2, "--restitution cannot be used with"),
    (["predict", "--restitution", "0", "--hops"], 0, "m = 10 kg"),  # no rebound: the seed's law, nothing listed
    (["predict", "--probe", "philae", "--restitution", "philae_td1_agilkia", "--hops"], 0, "settles in the crater"),
    (["predict", "--speed", "1 m/s", "--restitution", "0.5", "--json"], 0, "escapes: the first exit"),
    (["trade", "--probe", "mascot", "--speed", "0.3 m/s", "--restitution", "bouncy"], 1, "not a number nor a case"),
    (["predict", "--fidelity", "best"], 2, "is not one of law, auto, dem"),
    (["predict", "--fidelity", "auto"], 0, "no discrete-element run can be set up here"),
    (["predict", "--fidelity", "auto", "--scenarios", "missing.csv"], 2, "--fidelity cannot be used with"),
    (["trade", "--probe", "mascot", "--speed", "0.3 m/s", "--restitution", "1"], 1, "must be >= 0 and < 1"),
    (["trade", "--probe", "mascot", "--speed", "1 m/s", "--restitution", "0.5", "--json"], 0, '"escapes": true'),
    (["predict", "--d1", "0.01", "--k", "-1"], 1, "k must be >= 0"),
    (["predict", "--d1", "0.01", "--k", "1e300"], 1, "k = 1e+300"),
    (["predict", "--d1", "-1 m", "--k", "1"], 1, "d1 must be > 0"),
    (["predict", "--samples", "-1"], 2, "--samples"),
    (["predict", "--samples", "1000000000"], 1, "samples = 1000000000"),
    (["predict", "--samples", "10", "--seed", "-1"], 2, "--seed"),
    (["predict", "--samples", "abc"], 2, "--samples"),
    (["predict", "--probe", ""], 1, "unknown probe"),
    (["predict", "--body", "pluto"], 1, "unknown body"),
    (["predict", "--regolith", "cheese"], 1, "unknown regolith"),
    (["predict", "--model", "{model_bad.toml}"], 1, "must be positive"),
    (["predict", "--model", "{model_syntax.toml}"], 1, "not valid TOML"),
    (["predict", "--model", "{latin1.toml}"], 1, "not UTF-8"),
    (["predict", "--model", "{folder}"], 1, "is a folder"),
    (["predict", "--model", "/no/such/model.toml"], 1, "does not exist"),
    (["predict", "--catalog", "{catalog_huge.ecsv}"], 1, "mass = 1e+300"),
    (["predict", "--catalog", "{catalog_text.ecsv}"], 1, "catalog_text.ecsv"),
    # --- predict: nothing silently ignored
    (["predict", "--gravity", "1 m/s2", "--body", "ryugu"], 0, "replaces the gravity of ryugu"),
    (["predict", "--friction", "0.5", "--d1", "1 cm", "--k", "10"], 1, "friction not used"),
    (["predict", "--regolith", "moon", "--d1", "1 cm", "--k", "10"], 1, "regolith not used"),
    (["predict", "--scenarios", "{batch.csv}", "--json"], 2, "--json cannot be used with --scenarios"),
    (["predict", "--scenarios", "{batch.csv}", "--samples", "10"], 2, "--samples cannot be used"),
    (["predict", "--scenarios", "{batch.csv}", "--probe", "mascot"], 2, "--probe cannot be used"),
    (["predict", "--scenarios", "{batch.csv}", "--plot", "{folder}/x.png"], 2, "--plot cannot be used"),
    (["predict", "--out", "{folder}/x.csv"], 2, "--out is the output of --scenarios"),
    # --- predict: files it writes
    (["predict", "--plot", "{existing.png}"], 1, "exists: give --force"),
    (["predict", "--trajectory", "{existing.csv}"], 1, "exists: give --force"),
    (["predict", "--plot", "/no/such/folder/x.png"], 1, "does not exist"),
    (["predict", "--plot", "{folder}"], 1, "is a folder"),
    (["predict", "--plot", "{folder}/x.unknownformat"], 1, "cannot tell the figure format"),
    (["predict", "--trajectory", "{folder}/path.csv"], 0, "z_max"),
    # --- batch
    (["predict", "--scenarios", "{batch.csv}"], 0, "z_max [m]"),
    (["predict", "--scenarios", "{batch_g0.csv}"], 0, "z_max [m]"),
    (["predict", "--scenarios", "{batch_twice.csv}"], 1, "both give mass"),
    (["predict", "--scenarios", "{batch_nounit.csv}"], 1, "has no unit"),
    (["predict", "--scenarios", "{batch_bad.csv}"], 0, "invalid input"),
    (["predict", "--scenarios", "{batch_missing.csv}"], 1, "missing column"),
    (["predict", "--scenarios", "{empty.csv}"], 1, "empty"),
    (["predict", "--scenarios", "{folder}"], 1, "is a folder"),
    (["predict", "--scenarios", "{latin1.csv}"], 1, "not UTF-8"),
    (["predict", "--scenarios", "{batch.csv}", "--out", "{existing.csv}"], 1, "exists: give --force"),
    # --- simulate
    (["simulate", "--rate", "1e9 Hz"], 1, "samples"),
    (["simulate", "--rate", "0 Hz"], 1, "rate must be > 0"),
    (["simulate", "--rate", "-5"], 1, "rate must be > 0"),
    (["simulate", "--rate", "5 m"], 2, "is not a frequency"),
    (["simulate", "--pre-contact", "1e300 s"], 1, "samples"),
    (["simulate", "--pre-contact", "-1 s"], 1, "must be >= 0"),
    (["simulate", "--noise", "-1 m"], 1, "must be >= 0"),
    (["simulate", "--noise", "nan"], 1, "finite"),
    (["simulate", "--quantity", "jerk"], 2, "not one of"),
    (["simulate", "--accelerometer"], 1, "applies to --quantity acceleration"),
    (["simulate", "--k", "0", "--d1", "0.01"], 1, "never stops"),
    (["simulate", "--out", "{existing.csv}"], 1, "exists: give --force"),
    (["simulate", "--out", "/no/such/folder/r.csv"], 1, "does not exist"),
    # --- invert
    (["invert", GOOD], 1, "the probe is required"),
    (["invert", GOOD, "--probe", "okubo2022_sphere"], 1, "the gravity is required"),
    (["invert", GOOD, *LAB], 0, "grain strength"),
    (["invert", GOOD, "--probe", "okubo2022_sphere", "--regolith", "wet", "--body", "ryugu"], 1,
     "7.77e+04 times the gravity given (0.00015 m/s2 of ryugu)"),
    (["invert", "{huge.csv}", *LAB], 1, "beyond the +-10000 m"),
    (["invert", "{nounit.csv}", *LAB], 1, "has no unit"),
    (["invert", "{twodepths.csv}", *LAB], 1, "both give depth"),
    (["invert", "{unsorted.csv}", *LAB], 1, "not sorted"),
    (["invert", "{nan.csv}", *LAB], 1, "every row"),
    (["invert", "{empty.csv}", *LAB], 1, "empty"),
    (["invert", "{header_only.csv}", *LAB], 1, "no data rows"),
    (["invert", "{badunit.csv}", *LAB], 1, "unknown unit"),
    (["invert", "{wrongdim.csv}", *LAB], 1, "not convertible"),
    (["invert", "{text.csv}", *LAB], 1, "every row"),
    (["invert", "{never.csv}", *LAB], 1, "never shows contact"),
    (["invert", "{latin1.csv}", *LAB], 1, "not UTF-8"),
    (["invert", "{folder}", *LAB], 1, "is a folder"),
    (["invert", "/no/such/record.csv", *LAB], 1, "no such file"),
    (["invert", "{g0.csv}", *LAB], 1, "needs --impact-speed"),
    (["invert", GOOD, *LAB, "--bootstrap", "1"], 1, "at least 20"),
    (["invert", GOOD, *LAB, "--samples", "5"], 2, "--samples"),
    (["invert", GOOD, *LAB, "--method", "magic"], 1, "method must be"),
    (["invert", GOOD, *LAB, "--accelerometer"], 1, "acceleration records only"),
    (["invert", GOOD, *LAB, "--impact-speed", "-1 m/s"], 1, "contact_speed must be >= 0"),
    (["invert", GOOD, *LAB, "--impact-speed", "1e300 m/s"], 1, "contact_speed = 1e+300"),
    (["invert", GOOD, *LAB, "--impact-time", "nan"], 1, "impact_time = nan s is not within the record"),
    (["invert", GOOD, *LAB, "--impact-time", "1e300 s"], 1, "is not within the record"),
    (["invert", GOOD, *LAB, "--impact-speed", "0 m/s"], 1, "impact_speed must be > 0"),
    (["invert", GOOD, *LAB, "--plot", "{existing.png}"], 1, "exists: give --force"),
    (["invert", GOOD, *LAB, "--seed", "-3"], 2, "--seed"),
    # --- trade
    (["trade", "--probe", "mascot", "--speed", "0.01:1:100000000 m/s"], 1, "more than the 2e+07"),
    (["trade", "--probe", "mascot", "--speed", "0.01:1:10000000 m/s"], 1, "too large"),
    (["trade", "--probe", "mascot", "--samples", "100000000"], 1, "samples = 100000000"),
    (["trade", "--probe", "mascot", "--speed", "1e300 m/s"], 1, "contact_speed = 1e+300"),
    (["trade", "--probe", "mascot", "--drop-height", "1e12 m"], 1, "contact_speed"),
    (["trade", "--probe", "mascot", "--separation-speed", "1 cm/s"], 1, "drop heights only"),
    (["trade", "--probe", "mascot", "--seed", "-1"], 2, "--seed"),
    (["trade", "--probe", "mascot", "--percentile", "100"], 1, "percentile"),
    (["trade", "--probe", "mascot", "--percentile", "nan"], 1, "percentile"),
    (["trade", "--probe", "mascot", "--max-depth", "-1 cm"], 1, "max_depth"),
    (["trade", "--probe", "mascot", "--max-depth", "0"], 1, "max_depth"),
    (["trade", "--probe", "mascot", "--max-deceleration", "nan"], 1, "max_deceleration"),
    (["trade", "--probe", "mascot", "--max-depth", "5 kg"], 2, "is not a length"),
    (["trade", "--probe", "mascot", "--max-depth", "1 cm", "--envelope-resolution", "0"], 1, "envelope_resolution"),
    (["trade", "--probe", "mascot", "--envelope-resolution", "0.001"], 1, "--envelope-resolution apply to the design"),
    (["trade", "--probe", "mascot", "--percentile", "50"], 1, "--percentile apply to the design envelope"),
    (["trade", "--probe", "mascot", "--speed", ""], 1, "at least one value"),
    (["trade", "--probe", "mascot", "--speed", "log:0:1:5"], 1, "start > 0"),
    (["trade", "--probe", "mascot", "--speed", "1:0:3"], 1, "below start"),
    (["trade", "--probe", "mascot", "--speed", "0:1:2.5"], 1, "integer"),
    (["trade", "--probe", "nobody"], 1, "unknown probe"),
    (["trade", "--probe", "mascot", "--gravity-case", "heavy"], 1, "gravity case"),
    (["trade", "--probe", "mascot", "--layout", "tall"], 2, "--layout"),
    (["trade", "--probe", "mascot", "--format", "xlsx", "--out", "{folder}/t.xlsx"], 1, "unknown table format"),
    (["trade", "--probe", "mascot", "--out", "{folder}/t.unknown"], 1, "cannot tell the format"),
    (["trade", "--probe", "mascot", "--out", "{existing.csv}"], 1, "exists: give --force"),
    (["trade", "--probe", "mascot", "--plot", "{existing.png}"], 1, "exists: give --force"),
    (["trade", "--probe", "mascot", "--out", "/no/such/folder/t.csv"], 1, "does not exist"),
    (["trade", "--probe", "mascot", "--max-memory", "1 MB"], 1, "raise them with --max-evaluations and --max-memory"),
    (["trade", "--probe", "mascot", "--max-memory", "lots"], 2, "--max-memory"),
    (["trade", "--probe", "mascot", "--max-memory", "nan"], 1, "--max-memory must be a positive limit"),
    (["trade", "--probe", "mascot", "--max-evaluations", "-5"], 1, "--max-evaluations must be a positive limit"),
    (["trade", "--probe", "mascot", "--max-evaluations", "inf"], 0, "touchdown trade: 1 scenes"),
    (["trade", "--file", "{trade_int.toml}"], 1, "probe = 5 must be"),
    (["trade", "--file", "{trade_bool.toml}"], 1, "samples = True must be"),
    (["trade", "--file", "{trade_unknown.toml}"], 1, "unknown key"),
    (["trade", "--file", "{trade_syntax.toml}"], 1, "not valid TOML"),
    (["trade", "--file", "{trade_negative.toml}"], 1, "seed must be >= 0"),
    (["trade", "--file", "{latin1.toml}"], 1, "not UTF-8"),
    (["trade", "--file", "{folder}"], 1, "is a folder"),
    (["trade", "--file", "/no/such/study.toml"], 1, "does not exist"),
    (["trade", "--file", "{trade_good.toml}"], 0, "design envelope"),
    (["trade", "--probe", "mascot", "--body", "ryugu", "--speed", "0.1", "--max-depth", "1 mm"], 0, "even at zero"),
    (["trade", "--probe", "mascot", "--workers", "0"], 2, "--workers"),
    (["trade", "--probe", "mascot", "--chunk-size", "0"], 2, "--chunk-size"),
    # --- calibrate, reproduce, catalog, bench
    (["calibrate", "{drops_negative_k.ecsv}"], 1, "column 'k'"),
    (["calibrate", "--fracture-below", "nan"], 1, "fracture_below"),
    (["calibrate", "--fracture-below", "-1"], 1, "fracture_below"),
    (["calibrate", "--bootstrap", "1"], 1, "at least 20"),
    (["calibrate", "--seed", "-1"], 2, "--seed"),
    (["calibrate", "--out", "{existing.csv}"], 1, "exists: give --force"),
    (["calibrate", "{folder}"], 1, "is a folder"),
    (["calibrate", "{catalog_text.ecsv}"], 1, "not a readable ECSV"),
    (["reproduce", "--out", "{existing.csv}"], 1, "is a file, not a folder"),
    (["reproduce", "--out", "/no/such/folder/figures"], 1, "does not exist"),
    (["catalog", "validate", "{catalog_bad.ecsv}"], 1, "above its range"),
    (["catalog", "validate", "{catalog_huge.ecsv}"], 1, "mass = 1e+300"),
    (["catalog", "validate", "{folder}"], 1, "is a folder"),
    (["catalog", "validate", "{catalog_text.ecsv}"], 1, "catalog_text.ecsv"),
    (["catalog", "show", "ryugu"], 0, "bodies: 162173 Ryugu"),
    (["catalog", "show", "ryugu", "--json"], 2, "choose one with --kind"),
    (["catalog", "show", "ryugu", "--kind", "planets"], 2, "not one of"),
    (["catalog", "show", "bennu", "--kind", "bodies"], 0, "4.7e-05"),
    (["catalog", "list", "moons"], 2, "not one of"),
    (["bench", "--out", "{existing.csv}"], 1, "is a file, not a folder"),
    (["bench", "--seed", "-1"], 2, "--seed"),
    # --- issue 26: a bigger machine, outputs, records and files whose content contradicts what they say
    (["trade", "--probe", "mascot", "--workers", "16"], 0, "touchdown trade: 1 scenes"),
    (["predict", "--plot", "{folder}/same.png", "--trajectory", "{folder}/same.png"], 1, "are the same file"),
    (["trade", "--probe", "mascot", "--out", "{folder}/t.csv", "--plot", "{folder}/t.csv"], 1, "are the same file"),
    (["invert", GOOD, *LAB, "--plot", GOOD, "--force"], 1, "are the same file"),
    (["invert", "{ragged.csv}", *LAB], 1, "not a table of the header's columns (Expected 2 fields in line 3, saw 3)"),
    (["predict", "--scenarios", "{ragged.csv}"], 1, "not a table of the header's columns"),
    (["invert", "{lie_ms.csv}", *LAB], 1, "1.19e+06 times the gravity given (9.807 m/s2 of earth_lab)"),
    (["invert", "{lie_mm.csv}", *LAB], 1, "0.00119 times the gravity given"),
    (["invert", "{lie_km.csv}", *LAB], 1, "check the record's units"),
    (["invert", GOOD, "--probe", "mascot", "--body", "ryugu"], 1, "times the gravity given (0.00015 m/s2 of ryugu)"),
    (["predict", "--model", "{model_exponent_missing.toml}"], 1, "the exponent gravity model needs"),
    (["predict", "--model", "{model_lithostatic_exponent.toml}"], 1, "not to lithostatic"),
    (["predict", "--catalog", "{catalog_ryugu.ecsv}"], 0, "body ryugu: the entry of"),
    (["requirement", *LAB, "--speed", "1.77 m/s", "--noise", "1 km"], 0, "over 1e+06 (unresolved)"),
    (["requirement", "--probe", "philae", "--noise", "0.01 m", "--gravity-model", "bulk-strength"], 0, "unresolved"),
    (["requirement", *LAB, "--speed", "1.77 m/s", "--noise", "30 um", "--target", "50"], 0, "not monotonic"),
    (["requirement", *LAB, "--speed", "1.77 m/s", "--rate", "200 Hz", "--noise", "30 um"], 1, "raise the rate to at least 514 Hz"),
    (["trade", "--probe", "mascot", "--max-depth", "21.2 cm", "--percentile", "95"], 1, "give --samples"),
    (["catalog", "list", "probes", "--csv"], 0, "contact_speed [m / s]"),
    (["predict", "--k", "0", "--d1", "1 cm", "--trajectory", "{folder}/never.csv"], 1, "the probe never stops"),
    # --- dem (refused before LAMMPS runs)
    (["dem", "--probe", "mascot"], 1, "regolith ryugu has no grain size in the catalogue"),
    (["dem", "--probe", "mascot", "--regolith", "glass_beads", "--no-similar"], 1, "a similar, smaller scene is needed"),
    (["dem", "--probe", "mascot", "--regolith", "glass_beads"], 1, "the budget is 900 s"),  # its similar scene's cost
    (["dem", *LAB, "--speed", "1 m/s", "--width", "0"], 1, "--width and --depth of the box must be positive multiples"),
    (["dem", *LAB, "--speed", "1 m/s", "--youngs-modulus", "-1"], 1, "--youngs-modulus must be > 0 Pa"),
    (["dem", *LAB, "--speed", "1 m/s", "--budget", "0"], 1, "--budget must be a positive number of seconds"),
    (["dem", *LAB, "--np", "0"], 2, "--np"),
    (["dem", *LAB, "--speed", "-1 m/s"], 1, "contact_speed must be >= 0"),
    (["dem", *LAB, "--trace", "{existing.csv}"], 1, "exists: give --force"),
]

#: Words that a number which is not finite prints as.
NON_FINITE = re.compile(r"(?<![A-Za-z_])(nan|inf|-inf|NaN|Infinity)(?![A-Za-z_])")


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    return write_files(tmp_path_factory.mktemp("hostile"))


def _snapshot(folder):
    return {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}


@pytest.mark.parametrize(("argv", "code", "message"), CASES, ids=[" ".join(c[0])[:80] for c in CASES])
def test_hostile(files, capsys, argv, code, message):
    folder = files["good.csv"].parent
    names = {name: str(path) for name, path in files.items()}
    argv_given, argv = argv, [re.sub(r"\{([^}]+)\}", lambda m: names[m.group(1)], arg) for arg in argv]
    before = _snapshot(folder)
    returned = main(argv)  # a traceback would fail the test here
    out = capsys.readouterr()
    shown = out.err if code else out.out
    assert returned == code, f"exit {returned}, expected {code}\nstdout: {out.out[-2000:]}\nstderr: {out.err[-2000:]}"
    assert message in shown, f"'{message}' not in: {shown[-2000:]}"
    if code:
        assert out.out == "" and len(out.err.strip().splitlines()) == 1, "an error is one line on stderr, nothing else"
    if "{batch_bad.csv}" not in argv_given:  # the batch output echoes its bad input cells ('nan'), flagged invalid
        assert not NON_FINITE.findall(out.out), "a number that is not finite was printed"
    after = _snapshot(folder)
    assert {name: data for name, data in after.items() if name in before} == before, "a file was changed"
    assert not [name for name in after if name.endswith(".part")], "a temporary file was left"
