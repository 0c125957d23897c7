"""What several jobs share: the scene (probe, gravity, regolith, contact speed), Monte Carlo draws, and the one rule
for every file the tool writes."""
