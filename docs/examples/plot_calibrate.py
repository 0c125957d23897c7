"""
Recalibrate from your own drops
===============================

The model's constants C, alpha, the rigid plateau R and the d1 factor are refitted from laboratory drops. Here the
seed's Table 2 is the data; a file of your own drops in the same columns takes its place
(``touchdown.calibrate("my_drops.ecsv", out="my_model.toml")``, then ``touchdown.predict(..., model="my_model.toml")``).
"""

from matplotlib.figure import Figure

import touchdown
from touchdown.physics import load_model

result = touchdown.calibrate(bootstrap=100, seed=1)
print(result.report())

# %%
# Each refitted constant with its bootstrap 95 % interval, beside the shipped constant and its one-sigma spread. The
# refit on the same drops lands inside the shipped spread for C, alpha and the d1 factor and at its edge for the rigid
# plateau R (0.71 against 1.0 +- 0.3); the intervals say how well the drops fix each one (alpha hardly at all).
shipped = load_model()
names = list(result.constants)
figure = Figure(figsize=(8, 2.8), layout="constrained")
for ax, name in zip(figure.subplots(1, len(names)), names, strict=True):
    low, high = result.intervals[name]
    ax.errorbar([0], [result.constants[name]], yerr=[[result.constants[name] - low], [high - result.constants[name]]],
                fmt="o", capsize=3, label="refit (95 %)")
    constant = getattr(shipped, name)
    ax.errorbar([1], [constant.value], yerr=[constant.sigma], fmt="s", capsize=3, label="shipped (1 sigma)")
    ax.set(title=name, xticks=[0, 1], xlim=(-0.6, 1.6))
    ax.set_xticklabels(["refit", "shipped"], fontsize=8)
figure.axes[0].legend(fontsize=7, loc="best")

# %%
# Run as a script, the example saves its figure beside it; in a notebook, a cell ending in ``figure`` shows it.
figure.savefig("calibrate.png", dpi=120)
