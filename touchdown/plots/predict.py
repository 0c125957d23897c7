"""Figures of a prediction: depth against time, speed against depth, deceleration against time."""

from __future__ import annotations

import astropy.units as u

from ._figure import subplots


def plot_prediction(prediction):
    """A three-panel matplotlib Figure (z(t), v(z), a(t)) of ``prediction``."""
    path_data = prediction.trajectory()
    fig, axes = subplots(1, 3, figsize=(12, 3.8))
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
    fig.suptitle(title, fontsize=10)
    return fig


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
