"""The Python API is typed: `mypy --strict` passes on a user script that calls each public function, and a wrong
argument type is caught (issue 21)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]
SCRIPT = ROOT / "tests" / "typing" / "user_script.py"


def _mypy(path: Path, cache: Path) -> subprocess.CompletedProcess:
    pytest.importorskip("mypy")
    # the source tree first: an editable install leaves only the catalogues under site-packages/touchdown
    env = dict(os.environ, MYPYPATH=str(ROOT))
    return subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--follow-imports=silent", "--cache-dir", str(cache), str(path)],
        capture_output=True, text=True, env=env, check=False,
    )


def test_a_user_script_passes_mypy_strict(tmp_path):
    run = _mypy(SCRIPT, tmp_path / "cache")
    assert run.returncode == 0, run.stdout + run.stderr


def test_a_wrong_argument_type_is_caught(tmp_path):
    bad = tmp_path / "bad.py"
    bad.write_text('import touchdown\n\ntouchdown.predict(probe="mascot", samples="many")\n')
    run = _mypy(bad, tmp_path / "cache")
    assert run.returncode == 1 and 'Argument "samples" to "predict" has incompatible type "str"' in run.stdout
