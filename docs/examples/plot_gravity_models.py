"""
Compare the gravity models for a scene
======================================

At small-body gravity the evidence on how drag scales with gravity is split. Every prediction carries the answer
under each gravity option: k ~ g (the seed's), k independent of g, k ~ g plus the regolith's bulk strength where the
catalogue gives one, and the Froude-aware law fitted on touchdown's discrete-element series. When they differ by
more than a factor 2 in z_max, t_stop or the peak deceleration, the scene is model-limited, which a design review
must know.
"""

from matplotlib.figure import Figure

import touchdown
from touchdown.workflows.predict.result import CASE_LABELS

philae = touchdown.predict(probe="philae")
huygens = touchdown.predict(probe="huygens")
for result in (philae, huygens):
    print(repr(result))
    for warning in result.warnings:  # shown, not silenced: the model-limited verdict is one of them
        if warning.startswith("model-limited"):
            print("  warning:", warning[:160], "...")

# %%
# z_max (top) and t_stop (bottom) under each gravity option; a logarithmic axis, so points rather than bars. Huygens
# is limited by its stopping time (a factor 2.6), not by its depth (a factor 1.6):
figure = Figure(figsize=(7.5, 5.5), layout="constrained")
axes = figure.subplots(2, 2, sharex="col")
for column, (result, name) in enumerate(((philae, "Philae at 67P"), (huygens, "Huygens at Titan"))):
    cases = result.model_cases
    labels = [CASE_LABELS.get(case, case) for case in cases]
    for row, (quantity, unit) in enumerate((("z_max", "m"), ("t_stop", "s"))):
        values = [case[quantity].to_value(unit) for case in cases.values()]
        ax = axes[row, column]
        ax.plot(range(len(values)), values, "o", ms=7)
        for i, value in enumerate(values):
            ax.annotate(f"{value:.3g}", (i, value), textcoords="offset points", xytext=(6, 0), fontsize=8)
        ax.set(yscale="log", ylabel=f"{quantity} [{unit}]", xticks=range(len(values)), xlim=(-0.5, len(values) - 0.3))
        ax.set_xticklabels(labels, rotation=20, ha="right", fontsize=8)
        ax.grid(True, which="both", alpha=0.3)
    axes[0, column].set_title(f"{name}: {result.model_robustness}")

# %%
# Run as a script, the example saves its figure beside it; in a notebook, a cell ending in ``figure`` shows it.
figure.savefig("gravity_models.png", dpi=120)
