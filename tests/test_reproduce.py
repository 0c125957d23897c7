"""`touchdown reproduce` regenerates the seed's figures and the Table 2 comparison."""

import json

from touchdown.cli import main


def test_reproduce_writes_figures_and_table(tmp_path, capsys):
    assert main(["reproduce", "--out", str(tmp_path), "--bootstrap", "30"]) == 0
    report = json.loads(capsys.readouterr().out)
    for name in ("fig5_zmax.png", "fig7_d1_k.png", "fig8_scaling.png", "table.md", "table.csv"):
        assert (tmp_path / name).stat().st_size > 500
    assert len((tmp_path / "table.md").read_text().splitlines()) == 2 + 42
    summary = report["summary"]
    assert abs(summary["printed_median_ratio"] - 1) < 0.05
    assert summary["catalogue_rms_log10_fitted_rows"] <= 0.11
