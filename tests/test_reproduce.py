"""`touchdown reproduce` regenerates the seed's figures and the Table 2 comparison."""

import json

from touchdown.cli import main


def test_reproduce_writes_figures_and_table(tmp_path, capsys):
    assert main(["reproduce", "--out", str(tmp_path), "--bootstrap", "30", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    names = ("fig5_zmax.png", "fig7_d1_k.png", "fig8_scaling.png", "table.md", "table.csv", "lowg_trends.png")
    names += ("lowg_touchdowns.png", "lowg_trends.md", "lowg_trends.csv", "lowg_touchdowns.md", "lowg_touchdowns.csv")
    names += ("rebound_cases.md", "rebound_cases.csv", "froude_series.md", "froude_series.csv", "froude_law.png")
    names += ("froude_series.png", "froude_series_s850c01h.md", "froude_series_s850c01h.csv")
    for name in names:
        assert (tmp_path / name).stat().st_size > 500
    assert set(report["files"]) == {str(tmp_path / name) for name in names}
    trends = (tmp_path / "lowg_trends.md").read_text()
    assert "| murdoch2017 | z_max vs v0 |" in trends and "not run: the finding is about rebound" in trends
    assert "osiris_rex_tag_bennu" in (tmp_path / "lowg_touchdowns.md").read_text()
    assert len((tmp_path / "table.md").read_text().splitlines()) == 2 + 42
    summary = report["summary"]
    assert abs(summary["printed_median_ratio"] - 1) < 0.05
    assert summary["catalogue_rms_log10_fitted_rows"] <= 0.11


def test_reproduce_prints_a_short_summary(tmp_path, capsys):
    """Its normal output is a summary a reader takes in at a glance (JSON only under --json)."""
    assert main(["reproduce", "--out", str(tmp_path), "--bootstrap", "20"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("touchdown reproduce: 19 files") and "trends met: lithostatic" in out
    assert "Froude-aware law   a = " in out and "nominal bracket holds the mean of" in out
    assert "S850C01h sand      the cases' 5-95 % holds every point of" in out
    assert "{" not in out and len(out.splitlines()) <= 7
