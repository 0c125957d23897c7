"""A user's script calling each public API function: `mypy --strict` must pass on it (tests/test_typing.py). It is
type-checked, never run."""

from __future__ import annotations

import touchdown
from touchdown.physics import DragLaw, load_model

model = load_model().with_law(DragLaw())
result = touchdown.predict(probe="mascot", speed="0.11 m/s", until="1 s", restitution=0.3, samples=100, seed=1,
                           model=model)
depth: float = float(result.z_max.to_value("m"))
lines: str = result.report()
telemetry = touchdown.simulate(result, rate="1 kHz", noise="1e-4 m/s2", quantity="acceleration", seed=1)
inversion = touchdown.invert(telemetry.record(), probe="mascot", body="ryugu", impact_speed="0.11 m/s", seed=1)
summary: dict[str, object] = inversion.to_dict()
needed = touchdown.requirement("mascot", sensor="accelerometer", noise="0.01 m/s2", target=2.0)
verdict: str = needed.report()
joint = touchdown.invert_joint([telemetry.record(), telemetry.record()], probe="mascot", body="ryugu",
                               impact_speeds=["0.11 m/s", "0.11 m/s"], seed=1)
joint_summary: dict[str, object] = joint.to_dict()
trade = touchdown.trade("mascot", "ryugu", "ryugu", speed="0.05, 0.1 m/s", max_depth="15 cm", restitution="0.3")
rows: int = trade.rows
run = touchdown.dem("okubo2022_sphere", body="earth_lab", regolith="glass_beads", speed="0.5 m/s", budget=60.0)
depth_dem: float = run.z_max
