"""The unit-aware formulary: Quantities in any unit, SI Quantities out, the same numbers as the kernels."""

import astropy.units as u
import numpy as np
import pytest

from touchdown.exceptions import InputError
from touchdown.kernels import scaling
from touchdown.physics import formulary

#: Pure unit conversion and arithmetic: only rounding differs.
ROUNDING = 1e-14


def test_equivalent_density_of_the_seed_sphere():
    rho = formulary.equivalent_density(1.126 * u.g, 12.7 * u.mm)
    assert rho.unit == u.kg / u.m**3
    assert rho.value == pytest.approx(1049.85, rel=1e-5)  # the seed's 1050 kg/m3 from its rounded mass


def test_formulas_match_kernels_across_units(model):
    rho_p = 1050 * u.kg / u.m**3
    d1s = formulary.inertial_length_rigid(0.45, 1.5 * u.g / u.cm**3, rho_p, 1.27 * u.cm)
    assert d1s.to_value(u.m) == pytest.approx(scaling.inertial_length_rigid(0.45, 1500, 1050, 0.0127), rel=ROUNDING)
    ks = formulary.depth_drag_rigid(0.45, 1500 * u.kg / u.m**3, rho_p, 1.126 * u.g, 980 * u.cm / u.s**2, 12.7 * u.mm)
    expected = scaling.depth_drag_rigid(0.45, 1500, 1050, 1.126e-3, 9.8, 0.0127)
    assert ks.unit == u.kg / u.s**2 and ks.value == pytest.approx(expected, rel=ROUNDING)
    pi = formulary.strength_number(150 * u.MPa, rho_p, 1.2 * u.m / u.s, model)
    assert pi.value == pytest.approx(150e6 / 1000 / (1050 * 1.44), rel=ROUNDING)
    ratio = formulary.depth_drag_ratio(pi, model)
    assert ratio.value == pytest.approx(max(1.0, 2.4 * pi.value**-0.32), rel=ROUNDING)
    fr = formulary.froude_number(1.2 * u.m / u.s, 9.8 * u.m / u.s**2, 12.7 * u.mm)
    assert fr.value == pytest.approx(1.44 / (9.8 * 0.0127), rel=ROUNDING)


def test_wrong_units_and_unphysical_values():
    with pytest.raises(u.UnitConversionError):
        formulary.equivalent_density(1 * u.m, 1 * u.m)
    with pytest.raises(InputError, match="diameter must be > 0"):
        formulary.equivalent_density(1 * u.kg, 0 * u.m)
    with pytest.raises(InputError, match="friction"):
        formulary.inertial_length_rigid(np.nan, 1000 * u.kg / u.m**3, 1000 * u.kg / u.m**3, 1 * u.m)
