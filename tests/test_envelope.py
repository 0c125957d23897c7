"""Design envelopes where z_max is not monotonic in speed: the two reproductions of issue 12, and a property test of
the safe intervals against a brute-force scan of the trade table over random groups."""

import functools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from touchdown.catalogue import load_catalog
from touchdown.physics import load_model
from touchdown.workflows.trade.envelope import ENVELOPE_SPEED_CAP
from touchdown.workflows.trade.run import run_trade
from touchdown.workflows.trade.study import build_grid
from touchdown.workflows.trade.study_file import load_study

#: A crossing is refined to 1e-10; the intervals are printed to 6 significant digits (half a unit of the sixth
#: digit is at most 5e-6 relative).
PRINTED_RTOL = 1e-5
#: The brute-force scan of the property test: contact speeds from 1e-4 to 30 m/s.
BRUTE_SPEEDS = np.geomspace(1e-4, 30.0, 1500)


@functools.cache
def shipped():
    """The shipped catalogue and model (loaded here, not as fixtures, so that hypothesis does not print them)."""
    return load_catalog(), load_model()


def trade(catalog, model, **options):
    return run_trade(build_grid(catalog, load_study(catalog, **options)), model)


def intervals_of(text: str) -> list[tuple[float, float]]:
    """'0 to 0.0095; 0.0104 to 100 (cap)' -> [(0, 0.0095), (0.0104, 100)]."""
    if text == "none":
        return []
    pairs = [part.replace("(cap)", "").split(" to ") for part in text.split("; ")]
    return [(float(low), float(high)) for low, high in pairs]


def test_percentile_envelope_not_fooled_by_a_dip(catalog, model):
    """Issue 12: the p95 z_max of Philae on wet grains is 0.2141 m at 0.01 m/s, above a 21.2 cm limit, yet the bracketed
    root called everything below 0.01612 m/s safe."""
    speeds = "0.01, 0.012, 0.0147, 0.0178, 0.02, 0.0215 m/s"
    options = dict(probe="philae", body="ryugu", regolith="wet", speed=speeds, samples=200, seed=3)
    result = trade(catalog, model, max_depth="21.2 cm", **options)
    table, row = result.table, result.envelope.iloc[0]
    over = table.loc[table["z_max_p95 [m]"] > 0.212, "contact_speed [m/s]"].min()
    assert over == pytest.approx(0.01)  # the table shows an unsafe speed ...
    assert row["max_contact_speed [m/s]"] < over  # ... and the headline stays below it
    assert row["z_max_at_limit [m]"] == pytest.approx(0.212, rel=1e-8)
    assert "not monotonic" in row["status"]
    for low, high in intervals_of(row["safe_contact_speed [m/s]"]):  # no unsafe table row inside a safe interval
        inside = table["contact_speed [m/s]"].between(low * (1 + PRINTED_RTOL), high * (1 - PRINTED_RTOL))
        assert (table.loc[inside, "z_max_p95 [m]"] <= 0.212).all()


def test_nominal_envelope_with_a_bump(catalog, model):
    """Issue 12: with the constants `touchdown calibrate` refits from Table 2, MASCOT on Mars reaches 4.861-4.869 cm at
    0.68-0.70 m/s, above a 4.84 cm limit, yet 'up to 3.969 m/s' was reported as within it."""
    calibrated = model.with_values(
        strength_coefficient=2.2794, strength_exponent=0.32413, rigid_ratio=0.70836, d1_factor=0.44988
    )
    speeds = "0.6, 0.65, 0.68, 0.7, 0.75, 0.8, 0.9, 1.0 m/s"
    result = trade(catalog, calibrated, probe="mascot", body="mars", speed=speeds, max_depth="4.84 cm")
    table, row = result.table, result.envelope.iloc[0]
    assert (table.loc[table["contact_speed [m/s]"].between(0.68, 0.7), "z_max [m]"] > 0.0484).all()
    assert row["max_contact_speed [m/s]"] < 0.68
    safe = intervals_of(row["safe_contact_speed [m/s]"])
    assert len(safe) == 2 and safe[1][0] > 0.7 and safe[1][1] == pytest.approx(3.969, rel=1e-3)


def _runs(flags: np.ndarray):
    """(start, stop) index pairs of the runs of equal values in ``flags``."""
    edges = np.flatnonzero(flags[1:] != flags[:-1]) + 1
    starts = np.concatenate([[0], edges])
    return list(zip(starts, np.concatenate([edges, [flags.size]]), strict=True))


@settings(max_examples=30, derandomize=True, deadline=None)
@given(
    probe=st.sampled_from(["mascot", "philae", "okubo2022_sphere", "minerva_ii_1"]),
    body=st.sampled_from(["ryugu", "bennu", "moon", "mars", "earth_lab"]),
    regolith=st.sampled_from(["wet", "dry", "S650C02h", "glass_beads", "ryugu", "moon"]),
    depth_quantile=st.floats(0.05, 0.95),
    decel_quantile=st.floats(0.05, 0.95) | st.none(),
    samples=st.sampled_from([0, 24]),
)
def test_safe_intervals_against_brute_force(probe, body, regolith, depth_quantile, decel_quantile, samples):
    """Every brute-force speed inside a reported safe interval is within the limits and every one outside is not,
    except in runs narrower than the stated scan step; the headline is the first exit from safety."""
    catalog, model = shipped()
    options = dict(probe=probe, body=body, regolith=regolith, samples=samples, seed=5)
    column = "_p95" if samples else ""
    brute = trade(catalog, model, speed=list(BRUTE_SPEEDS), **options).table
    depth, decel = brute[f"z_max{column} [m]"].to_numpy(), brute[f"peak_deceleration{column} [m/s2]"].to_numpy()
    max_depth = float(np.quantile(depth, depth_quantile))  # limits the curves cross somewhere in the scan
    max_decel = None if decel_quantile is None else float(np.quantile(decel, decel_quantile))
    limits = dict(max_depth=max_depth) | ({} if max_decel is None else dict(max_deceleration=max_decel))
    row = trade(catalog, model, speed="0.1", **options, **limits).envelope.iloc[0]
    safe = intervals_of(row["safe_contact_speed [m/s]"])
    step = row["scan_step"]
    assert 0 < step <= 0.01

    within = depth <= max_depth
    if max_decel is not None:
        within &= decel <= max_decel
    reported = np.zeros(BRUTE_SPEEDS.size, bool)
    near_edge = np.zeros(BRUTE_SPEEDS.size, bool)
    for low, high in safe:
        reported |= (BRUTE_SPEEDS >= low) & (BRUTE_SPEEDS <= high)
        for edge in (low, high):
            near_edge |= np.abs(BRUTE_SPEEDS / max(edge, 1e-300) - 1) < PRINTED_RTOL
    for start, stop in _runs(within):
        inner_width = BRUTE_SPEEDS[stop - 1] / BRUTE_SPEEDS[start] - 1
        if inner_width < step:  # narrower than the scan step: the envelope may miss it, and says so
            continue
        disagree = (reported[start:stop] != within[start:stop]) & ~near_edge[start:stop]
        assert not disagree.any(), f"run {BRUTE_SPEEDS[start]:.4g}-{BRUTE_SPEEDS[stop - 1]:.4g} m/s misreported"

    headline = row["max_contact_speed [m/s]"]
    if safe and safe[0][0] == 0.0:
        expected = np.inf if safe[0][1] >= ENVELOPE_SPEED_CAP else safe[0][1]
        assert headline == pytest.approx(expected, rel=PRINTED_RTOL)
    else:
        assert headline == 0.0
    below = BRUTE_SPEEDS < headline * (1 - PRINTED_RTOL)
    first_unsafe_run = next(((a, b) for a, b in _runs(within) if not within[a]), None)
    if first_unsafe_run is not None and below[first_unsafe_run[0]]:  # brute force found an exit below the headline
        a, b = first_unsafe_run
        assert BRUTE_SPEEDS[b - 1] / BRUTE_SPEEDS[a] - 1 < step  # ... only one too narrow for the scan
    if 0 < headline < np.inf:
        at_limit = {"depth": (row["z_max_at_limit [m]"], max_depth)}
        if max_decel is not None:
            at_limit["deceleration"] = (row["peak_deceleration_at_limit [m/s2]"], max_decel)
        value, limit = at_limit[row["limited_by"]]
        assert value == pytest.approx(limit, rel=1e-8)
