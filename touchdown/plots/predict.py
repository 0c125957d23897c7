"""Figures of a prediction: depth against time, speed against depth, deceleration against time."""

from __future__ import annotations

import astropy.units as u
import numpy as np

from ._figure import subplots


def plot_prediction(prediction):
    """A three-panel matplotlib Figure (z(t), v(z), a(t)) of ``prediction``; with a rebound (``prediction.hops``) a
    fourth panel, the height against time of the whole sequence with the contacts marked."""
    path_data = prediction.trajectory()
    hops = prediction.hops
    fig, axes = subplots(1, 3 if hops is None else 4, figsize=(12 if hops is None else 16, 3.8))
    title = f"{_scene(prediction)}\n{prediction.regime}; z_max = {prediction.z_max.to(u.mm):.3g}, t_stop = {prediction.t_stop:.3g}"
    if not path_data:
        for ax in axes:
            ax.text(0.5, 0.5, "no stop (k = 0)", ha="center", va="center", transform=ax.transAxes)
    else:
        t = path_data["time"].to_value(u.s)
        z = path_data["depth"].to_value(u.mm)
        v = path_data["velocity"].to_value(u.m / u.s)
        a = path_data["acceleration"].to_value(u.m / u.s**2)
        axes[0].plot(t, z)
        axes[0].set(xlabel="time since contact [s]", ylabel="depth z [mm]", title="z(t)")
        axes[0].invert_yaxis()
        axes[1].plot(z, v)
        axes[1].set(xlabel="depth z [mm]", ylabel="speed v [m/s]", title="v(z)")
        axes[2].plot(t, -a)
        axes[2].set(xlabel="time since contact [s]", ylabel="deceleration [m/s$^2$]", title="deceleration(t)")
    if hops is not None:
        _sequence(axes[3], hops, prediction.scene.gravity)
    fig.suptitle(title, fontsize=10)
    return fig


def _sequence(ax, hops, gravity: float) -> None:
    """Height above the surface against time over the contacts and the hops between them (uniform gravity)."""
    start = 0.0
    for i in range(hops.contacts):
        duration = hops.contact_times[i]
        ax.plot([start, start + duration], [-hops.depths[i]] * 2, color="C3", lw=3,
                label="contact (at z_max)" if i == 0 else None)
        start += duration
        if i < hops.exit_speeds.size:
            flight = hops.hop_times[i] if np.isfinite(hops.hop_times[i]) else 4 * hops.exit_speeds[i] / gravity
            t = np.linspace(0.0, flight, 100)
            ax.plot(start + t, hops.exit_speeds[i] * t - 0.5 * gravity * t**2, color="C0",
                    label="hop" if i == 0 else None)
            start += flight
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set(xlabel="time since the first contact [s]", ylabel="height above the surface [m]",
           title=f"{hops.contacts} contact(s): " + ("escapes" if hops.escapes else "to rest"))
    ax.legend(fontsize=7)


def _scene(prediction) -> str:
    """'mascot on ryugu (g = 0.000150 m/s2), regolith ryugu, v0 = 0.11 m/s, okubo2022': the scene a figure shows."""
    scene, labels = prediction.scene, prediction.scene.labels
    probe = labels.get("probe", f"{scene.mass:.3g} kg, {scene.diameter:.3g} m probe")
    body = labels.get("body", "custom gravity")
    regolith = labels.get("regolith", "custom regolith" if scene.friction is not None else "given d1 and k")
    return (
        f"{probe} on {body} (g = {scene.gravity:.3g} m/s$^2$), regolith {regolith}, v0 = {scene.contact_speed:.3g} m/s;"
        f" {prediction.model}"
    )
