"""The rebound model held against what happened (issue 24): each real case under each restitution option of the
catalogue, head-on at the catalogue's nominal gravity. Checks of order, never fits (docs/validation.md, After the
stop)."""

from __future__ import annotations

import math

import pandas as pd

from ...catalogue import Catalog
from ...physics.constants import ModelConstants
from ..common.hops import choose_restitution, format_duration, hop_sequence
from ..common.rows import evaluate_scenes
from ..common.scene import SceneRequest, build_scene

#: The restitution options compared: no rebound, then the catalogue's cases with an e_n, weakest first.
OPTIONS = ("none", "collide_dust", "philae_td1_agilkia", "durda2011")
_MURDOCH = dict(mass=2700.0 * math.pi / 6 * 0.1**3, diameter=0.1, friction=0.7, bulk_density=1600.0, grain_strength=1e8)
#: The real cases: a label and the scene (catalogue names, or Murdoch et al. 2017's 10 cm aluminium sphere in quartz
#: sand, with the sand assumed as in the low-gravity trends).
CASES = (
    ("Philae TD1 (67P)", dict(probe="philae", contact_speed=1.0)),
    ("MASCOT (Ryugu)", dict(probe="mascot")),
    ("MINERVA-II1 (Ryugu)", dict(probe="minerva_ii_1")),
    ("OSIRIS-REx TAG (Bennu)", dict(probe="osiris_rex_tagsam")),
    ("Murdoch 2017, 0.2 m/s2, 0.40 m/s", dict(_MURDOCH, gravity=0.2, contact_speed=0.4)),
    ("Murdoch 2017, 1 m/s2, 0.02 m/s", dict(_MURDOCH, gravity=1.0, contact_speed=0.02)),
)


def rebound_validation(catalog: Catalog, model: ModelConstants) -> pd.DataFrame:
    """One row per (case, option): the e_n, the first exit speed [m/s] and hop [s], the contacts, the settle time
    [s] and whether it escapes (None: the escape speed is not known)."""
    rows = []
    for case, request in CASES:
        scene = build_scene(catalog, SceneRequest(**request))
        for option in OPTIONS:
            restitution = choose_restitution(None if option == "none" else option)
            base = {"case": case, "option": option, "restitution": restitution.value}
            if not restitution.rebounds:
                row = evaluate_scenes(model, scene.values(), energy=False, flags=False)
                rows.append(base | {"first_exit_speed": 0.0, "first_hop_time": math.nan, "contacts": 1,
                                    "settle_time": float(row["t_stop"]), "escapes": False})
                continue
            hops = hop_sequence(scene, model, restitution)
            rows.append(base | {
                "first_exit_speed": hops.first_exit_speed,
                "first_hop_time": float(hops.hop_times[0]) if hops.hop_times.size else math.nan,
                "contacts": hops.contacts,
                "settle_time": hops.settle_time,
                "escapes": hops.escapes,
            })
    return pd.DataFrame(rows)


def rebound_markdown(table: pd.DataFrame) -> str:
    """The comparison as a Markdown table (durations in s, min or h)."""
    lines = ["| case | e_n option | first exit [m/s] | first hop | contacts | settles after | escapes |",
             "|---|---|---|---|---|---|---|"]
    for _, r in table.iterrows():
        escapes = {True: "yes", False: "no", None: "not known"}[r["escapes"]]
        lines.append(
            f"| {r['case']} | {r['option']} ({r['restitution']:g}) | {r['first_exit_speed']:.3g} | "
            f"{format_duration(r['first_hop_time'])} | {r['contacts']} | {format_duration(r['settle_time'])} | {escapes} |"
        )
    return "\n".join(lines)

