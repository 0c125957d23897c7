"""
Compare the gravity models for a scene
======================================

At small-body gravity the evidence on how drag scales with gravity is split. Every prediction carries the answer
under each gravity option: k ~ g (the seed's), k independent of g, and k ~ g plus the regolith's bulk strength.
When they differ by more than a factor 2 the scene is model-limited, which a design review must know.
"""

import warnings

from matplotlib.figure import Figure

import touchdown

with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    philae = touchdown.predict(probe="philae")
    huygens = touchdown.predict(probe="huygens")

figure = Figure(figsize=(7, 3.5), layout="constrained")
axes = figure.subplots(1, 2)
for ax, result, name in zip(axes, (philae, huygens), ("Philae at 67P", "Huygens at Titan"), strict=True):
    cases = result.model_cases
    ax.bar(list(cases), [case["z_max"].to_value("m") for case in cases.values()], color=["C0", "C1", "C2"][: len(cases)])
    ax.set(yscale="log", ylabel="z_max [m]", xlabel="gravity option", title=f"{name}: {result.model_robustness}")
print(philae.report())
