"""The files the hostile pass (test_hostile.py) feeds the commands: good records and tables, and broken ones."""

from pathlib import Path

import numpy as np

#: A clean camera record of a lab drop (the seed's sphere on wet grains at 1.77 m/s), written by the tests' own code.
_TIMES = np.arange(-36, 70) / 12000.0


def _lab_depths() -> np.ndarray:
    import astropy.units as u

    from touchdown.catalogue import load_catalog
    from touchdown.kernels.trajectory import sample_motion
    from touchdown.physics import load_model
    from touchdown.workflows import build_scene
    from touchdown.workflows.predict import predict

    scene = build_scene(load_catalog(), probe="okubo2022_sphere", regolith="wet", contact_speed=1.77 * u.m / u.s)
    m, d1, k, g, v0 = predict(scene, load_model()).kernel_inputs
    depth, _, _ = sample_motion(m, d1, k, g, v0, _TIMES)
    return depth + np.random.default_rng(1).normal(0, 3e-6, _TIMES.size)  # 3 um: the free fall is resolved


def _model_text() -> str:
    return (Path(__file__).parent.parent / "catalogs" / "models" / "okubo2022.toml").read_text()


def write_files(folder: Path) -> dict[str, Path]:
    """Write every input file of the hostile table into ``folder``; returns them by name."""
    depth = _lab_depths()
    rows = "\n".join(f"{t:.17g},{z:.17g}" for t, z in zip(_TIMES, depth, strict=True))
    texts = {
        "good.csv": "time [s],depth [m]\n" + rows + "\n",
        "huge.csv": "time [s],depth [m]\n" + "\n".join(f"{t:.17g},{z * 1e300:.17g}" for t, z in zip(_TIMES, depth, strict=True)),
        "nounit.csv": "time,depth\n" + rows + "\n",
        "twodepths.csv": "time [s],depth [m],depth [mm]\n"
        + "\n".join(f"{t:.17g},{z:.17g},{1e3 * z:.17g}" for t, z in zip(_TIMES, depth, strict=True)),
        "unsorted.csv": "time [s],depth [m]\n0.002,0.001\n0.001,0.0005\n0.003,0.002\n",
        "nan.csv": "time [s],depth [m]\nnan,nan\ninf,1\n",
        "empty.csv": "",
        "header_only.csv": "time [s],depth [m]\n",
        "badunit.csv": "time [s],depth [furlongz]\n0,0\n",
        "wrongdim.csv": "time [s],depth [kg]\n0,0\n",
        "text.csv": "time [s],depth [m]\nzero,one\ntwo,three\n",
        "never.csv": "time [s],depth [m]\n0,-0.01\n0.001,-0.009\n0.002,-0.008\n",
        "g0.csv": "time [ms],acceleration [g0]\n0,1\n1,1\n",
        "batch.csv": "name,mass [kg],gravity [m/s2],speed [cm/s],diameter [cm],friction,bulk_density [kg/m3],"
        "grain_strength [kPa]\nmascot,10,1.5e-4,11,32.5,0.7,700,240\n",
        "batch_g0.csv": "mass [kg],gravity [g0],speed [m/s],diameter [m],friction,bulk_density [kg/m3],"
        "grain_strength [Pa]\n10,1,1,0.3,0.7,700,1e5\n",
        "batch_twice.csv": "mass [kg],mass [g],gravity [m/s2],speed [m/s],d1 [m],k [kg/s2]\n10,10000,1e-4,0.1,0.01,1\n",
        "batch_nounit.csv": "mass,gravity [m/s2],speed [m/s],d1 [m],k [kg/s2]\n10,1e-4,0.1,0.01,1\n",
        "batch_bad.csv": "mass [kg],gravity [m/s2],speed [m/s],d1 [m],k [kg/s2]\n-1,1e-4,0.1,0.01,1\n1e300,1,1,1,1\n"
        "x,1,1,1,1\n10,nan,1,1,1\n",
        "batch_missing.csv": "mass [kg],speed [m/s]\n1,1\n",
        "trade_int.toml": "[trade]\nprobe = 5\n",
        "trade_bool.toml": 'probe = "mascot"\nsamples = true\n',
        "trade_unknown.toml": 'probe = "mascot"\nspeeds = "0.1"\n',
        "trade_syntax.toml": "probe = [mascot\n",
        "trade_good.toml": '[trade]\nprobe = "mascot"\nspeed = "0.05, 0.1 m/s"\nmax_depth = "10 cm"\n',
        "trade_negative.toml": 'probe = "mascot"\nseed = -1\n',
        "model_bad.toml": "[constants.strength_coefficient]\nvalue = -1\n",
        "model_syntax.toml": "[constants\n",
        "catalog_bad.ecsv": "# %ECSV 1.0\n# ---\n# datatype:\n# - {name: name, datatype: string}\n"
        "# - {name: gravity, unit: m / s2, datatype: float64}\n# - {name: gravity_min, unit: m / s2, datatype: float64}\n"
        "# - {name: gravity_max, unit: m / s2, datatype: float64}\n# meta: {kind: bodies}\n# schema: astropy-2.0\n"
        "name gravity gravity_min gravity_max\nfar 8e-5 1e-5 7e-5\n",
        "catalog_huge.ecsv": "# %ECSV 1.0\n# ---\n# datatype:\n# - {name: name, datatype: string}\n"
        "# - {name: mass, unit: kg, datatype: float64}\n# - {name: contact_diameter, unit: m, datatype: float64}\n"
        "# meta: {kind: probes}\n# schema: astropy-2.0\nname mass contact_diameter\nheavy 1e300 0.3\n",
        "catalog_text.ecsv": "not an ecsv file at all\n",
        # issue 26: a ragged row, records whose units lie, model files that contradict themselves, a user catalogue
        # that replaces a shipped entry
        "ragged.csv": "time [s],depth [m]\n0,0\n0.001,0.002,3\n",
        "lie_ms.csv": "time [ms],depth [m]\n" + rows + "\n",
        "lie_mm.csv": "time [s],depth [mm]\n" + rows + "\n",
        "lie_km.csv": "time [s],depth [km]\n" + rows + "\n",
        "model_exponent_missing.toml": _model_text().replace('name = "okubo2022"', 'name = "x"\ngravity_model = "exponent"'),
        "model_lithostatic_exponent.toml": _model_text().replace('name = "okubo2022"', 'name = "x"\ngravity_model = '
                                                                 '"lithostatic"') + "\n[constants.gravity_exponent]\nvalue = 0.5\n",
        "catalog_ryugu.ecsv": "# %ECSV 1.0\n# ---\n# datatype:\n# - {name: name, datatype: string}\n"
        "# - {name: gravity, unit: m / s2, datatype: float64}\n# meta: {kind: bodies}\n# schema: astropy-2.0\n"
        "name gravity\nryugu 2e-4\n",
    }
    files = {}
    for name, text in texts.items():
        files[name] = folder / name
        files[name].write_text(text)
    files["latin1.csv"] = folder / "latin1.csv"
    files["latin1.csv"].write_bytes("time [s],depth [m]\n0,0\n# caf\xe9\n".encode("latin-1"))
    files["latin1.toml"] = folder / "latin1.toml"
    files["latin1.toml"].write_bytes('probe = "caf\xe9"\n'.encode("latin-1"))
    drops = (Path(__file__).parent.parent / "catalogs" / "experiments" / "okubo2022_table2.ecsv").read_text()
    lines = drops.splitlines()
    first_data = next(i for i, line in enumerate(lines) if line.startswith("Wet") or line.startswith("wet"))
    negative = lines.copy()
    fields = negative[first_data + 2].split()
    files["drops_negative_k.ecsv"] = folder / "drops_negative_k.ecsv"
    header = next(line for line in lines if not line.startswith("#"))
    k_column = header.split().index("k")
    fields[k_column] = "-" + fields[k_column].lstrip("-")
    negative[first_data + 2] = " ".join(fields)
    files["drops_negative_k.ecsv"].write_text("\n".join(negative) + "\n")
    files["folder"] = folder / "a_folder"
    files["folder"].mkdir()
    existing = folder / "existing.png"
    existing.write_text("keep me")
    files["existing.png"] = existing
    files["existing.csv"] = folder / "existing.csv"
    files["existing.csv"].write_text("keep me")
    return files
