"""Records of a whole rebound sequence (issue 24, item 4): simulate writes every contact, rise and flight; invert finds
the rebound, fits the penetration only (the law ends at rest) and reads the exit speed and e_n; a probe that only
recoils a little is not a rebound; e_n = 0 changes nothing."""

import math
import warnings

import numpy as np
import pytest

import touchdown
from touchdown.cli import main
from touchdown.workflows.invert.telemetry import Record

WET = dict(probe="okubo2022_sphere", regolith="wet", speed="1.77 m/s")
INVERT = dict(probe="okubo2022_sphere", body="earth_lab", regolith="wet", seed=1)
#: The exit speed is read from the flight's samples: within 4 of its standard errors (and 1 %) of the truth.
EXIT_SIGMAS = 4.0


def _quiet(function, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return function(*args, **kwargs)


@pytest.fixture(scope="module")
def sequence():
    truth = _quiet(touchdown.predict, **WET, restitution=0.3)
    depth = touchdown.simulate(truth, rate="12 kHz", noise="30 um", pre_contact="3 ms", seed=1)
    velocity = touchdown.simulate(truth, "velocity", rate="12 kHz", noise="1 mm/s", pre_contact="3 ms", seed=1)
    return truth, depth, velocity


def test_the_simulated_record_holds_every_contact_rise_and_flight(sequence):
    truth, telemetry, _ = sequence
    hops = truth.hops
    assert hops.contacts == 2 and hops.d1.size == hops.k.size == 2
    t, z = (telemetry.table.iloc[:, i].to_numpy() for i in (0, 1))
    first = t <= hops.contact_times[0]
    noise = 5 * 30e-6  # the record's pixels: 30 um
    assert z[first].max() == pytest.approx(hops.depths[0], abs=noise)  # the first crater
    # the flight's apex, v_out^2 / (2 g) above the surface, sampled at 12 kHz
    assert -z.min() == pytest.approx(hops.hop_heights[0], abs=noise)
    # the record ends at rest in the second crater, after the rises and the flight
    rise = 2 * hops.depths[0] / hops.exit_speeds[0]
    end = hops.contact_times.sum() + hops.hop_times[0] + rise
    assert t[-1] >= end and z[-1] == pytest.approx(hops.depths[1], abs=noise)


@pytest.mark.parametrize("which", [1, 2])
def test_the_inversion_fits_the_penetration_and_reads_the_rebound(sequence, which):
    truth, *records = sequence
    inversion = _quiet(touchdown.invert, records[which - 1].record(), **INVERT)
    rebound = inversion.rebound
    assert rebound is not None and rebound.cut_samples > 1000
    v_out = truth.hops.exit_speeds[0]
    assert abs(rebound.exit_speed - v_out) < max(EXIT_SIGMAS * rebound.exit_speed_stderr, 0.01 * v_out)
    assert rebound.restitution == pytest.approx(0.3, rel=0.02)
    assert inversion.goodness is not None and not inversion.goodness.misfit  # the law describes what is left
    s = inversion.strength
    assert s.regime == "fracture" and s.low95 < truth.scene.grain_strength < s.high95
    assert "the probe rebounds after the stop" in inversion.report() and inversion.to_dict()["rebound"]["restitution"]


def test_a_record_that_ends_in_the_crater_has_a_rebound_but_no_exit_speed(sequence):
    _, telemetry, _ = sequence
    record = telemetry.record()
    keep = record.time <= 0.015  # into the rise (the surface is reached at 18.8 ms): no flight to read
    partial = Record("partial", "depth", record.time[keep], record.values[keep], 0)
    inversion = _quiet(touchdown.invert, partial, **INVERT)
    assert inversion.rebound is not None and inversion.rebound.exit_speed is None  # still in the crater
    assert "ends before it leaves its crater" in inversion.report()


def test_a_small_recoil_is_not_a_rebound_and_no_rebound_changes_nothing():
    truth = _quiet(touchdown.predict, **WET)
    telemetry = touchdown.simulate(truth, rate="12 kHz", noise="30 um", pre_contact="3 ms", seed=1)
    plain = _quiet(touchdown.invert, telemetry.record(), **INVERT)
    assert plain.rebound is None
    # a bed's elastic recoil of 5 % of z_max after the stop: the probe stays in its crater
    record = telemetry.record()
    after = record.time > truth.t_stop.value
    recoiled = record.values.copy()
    recoiled[after] -= 0.05 * truth.z_max.value
    assert _quiet(touchdown.invert, Record("recoil", "depth", record.time, recoiled, 0), **INVERT).rebound is None
    # e_n = 0: the record and the inversion are today's to the last bit
    same = touchdown.simulate(_quiet(touchdown.predict, **WET, restitution=0.0), rate="12 kHz", noise="30 um",
                              pre_contact="3 ms", seed=1)
    assert np.array_equal(same.table.to_numpy(), telemetry.table.to_numpy())


def test_the_command_line_writes_and_reads_a_rebound_record(tmp_path, capsys):
    path = tmp_path / "sequence.csv"
    assert main(["simulate", "--probe", "okubo2022_sphere", "--regolith", "wet", "--speed", "1.77 m/s",
                 "--restitution", "0.3", "--rate", "12 kHz", "--noise", "30 um", "--pre-contact", "3 ms", "--seed",
                 "1", "--out", str(path)]) == 0
    capsys.readouterr()
    assert main(["invert", str(path), "--probe", "okubo2022_sphere", "--body", "earth_lab", "--regolith", "wet"]) == 0
    out = capsys.readouterr().out
    assert "a restitution e_n = 0.3" in out and math.isfinite(float(out.split("leaves the surface at ")[1].split()[0]))
