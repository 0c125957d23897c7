"""Figure of an inversion: v(z) of the data and the fit, the recorded quantity against time, and the residuals."""

from __future__ import annotations

import numpy as np

from ..exceptions import InputError
from ..kernels.trajectory import sample_motion
from ..workflows.invert.fitting import kinematics, model_quantity
from ._figure import subplots

#: How each recorded quantity is shown: the factor from SI and the unit of the axis.
_DISPLAY = {"depth": (1e3, "mm"), "velocity": (1.0, "m/s"), "acceleration": (1.0, "m/s$^2$")}


def plot_inversion(inversion):
    """A three-panel matplotlib Figure of ``inversion`` (a :class:`~touchdown.workflows.invert.result.Inversion`);
    :class:`InputError` when it has no fit (a record whose noise hides the contact)."""
    record, contact, fit, scene = inversion.record, inversion.contact, inversion.fit, inversion.scene
    if fit is None:
        raise InputError(f"nothing to plot: no fit ({inversion.strength.reason})")
    mass, gravity, accelerometer = scene.mass, scene.gravity, inversion.accelerometer
    window = (record.time >= contact.time) & (record.time <= contact.stop_time)
    dense = np.linspace(contact.time, contact.stop_time, 400)
    fig, axes = subplots(1, 3, figsize=(13, 3.8))
    try:
        _, z, v, _ = kinematics(record, contact, gravity, accelerometer)
        axes[0].plot(1e3 * z, v, ".", ms=3, label="record (reconstructed)")
    except Exception:  # a record too flat for the spline still gets the other panels
        pass
    zm, vm, _ = sample_motion(mass, fit.d1, fit.k, gravity, contact.speed, dense - contact.time, **inversion.terms)
    axes[0].plot(1e3 * zm, vm, "-", label="fit")
    axes[0].set(xlabel="depth z [mm]", ylabel="speed v [m/s]", title="v(z)")
    axes[0].legend(fontsize=8)

    def fitted(times):
        return model_quantity(record, contact, mass, gravity, accelerometer, fit.d1, fit.k, times, inversion.terms)

    scale, unit = _DISPLAY[record.quantity]
    axes[1].plot(record.time, scale * record.values, ".", ms=3, label="record")
    axes[1].plot(dense, scale * fitted(dense), "-", label=f"fit ({fit.method})")
    axes[1].axvline(contact.time, color="grey", ls="--", lw=1, label="contact")
    axes[1].set(xlabel="time [s]", ylabel=f"{record.quantity} [{unit}]", title="recorded quantity")
    axes[1].legend(fontsize=8)
    residual = record.values[window] - fitted(record.time[window])
    axes[2].plot(record.time[window], scale * residual, ".", ms=3, label="record - fit")
    axes[2].axhline(0, color="k", lw=1)
    axes[2].set(
        xlabel="time [s]", ylabel=f"residual [{unit}]", title=f"residuals (rms {scale * fit.rms:.2g} {unit})"
    )
    axes[2].legend(fontsize=8)
    s = inversion.strength
    label = {
        "fracture": f"Y_g ~ {s.median:.3g} Pa" if s.median else "",
        "rigid": f"Y_g >= {s.lower_bound:.3g} Pa" if s.lower_bound else "",
        "unidentifiable": "Y_g unidentifiable",
    }[s.regime]
    fig.suptitle(f"d1 = {fit.d1:.3g} m, k = {fit.k:.3g} kg/s2; {label}", fontsize=10)
    return fig
