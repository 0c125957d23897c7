"""numba keys a cache on the file that defines a function only, so a caller's cache would keep the old code of a
callee edited in another module. Each compiled module names the fingerprints of the modules it compiles in (CALLS):
an edit of a callee is seen because this test fails until the caller's CALLS is updated, which invalidates its cache.
"""

import importlib
import re
from pathlib import Path

import pytest

from touchdown.kernels._jit import fingerprint

#: Each compiled kernel module and the kernel modules whose compiled code its cache holds.
DEPENDS = {
    "_depth": ("_jit.py",),
    "_stop_time": ("_jit.py", "_depth.py"),
    "_compiled": ("_jit.py", "_depth.py", "_stop_time.py"),
    "_phase": ("_jit.py", "_depth.py", "_stop_time.py"),
    "_bulk": ("_jit.py", "_depth.py", "_stop_time.py", "_compiled.py", "_phase.py"),
}
KERNELS = Path(importlib.import_module("touchdown.kernels").__file__).parent


@pytest.mark.parametrize("module", DEPENDS)
def test_each_cache_is_keyed_on_the_code_it_compiles_in(module):
    calls = importlib.import_module(f"touchdown.kernels.{module}").CALLS
    expected = {name: fingerprint(name) for name in DEPENDS[module]}
    assert calls == expected, f"update CALLS in touchdown/kernels/{module}.py to {expected} (this invalidates its cache)"


def test_every_cross_module_call_is_declared():
    """Every kernel module a compiled module imports from is in its CALLS."""
    for module, declared in DEPENDS.items():
        text = (KERNELS / f"{module}.py").read_text()
        imported = {f"{name}.py" for name in re.findall(r"^from \.(_[a-z_]+) import", text, re.M)}
        assert imported <= set(declared), (module, imported - set(declared))


def test_an_edit_of_a_callee_is_seen(tmp_path):
    """Editing _depth.py (one constant) changes the fingerprint that _stop_time.py and _compiled.py must carry; editing
    only its own CALLS does not."""
    text = (KERNELS / "_depth.py").read_text()
    edited = tmp_path / "_depth.py"
    edited.write_text(text.replace("ROOT_MAX_STEPS = 12", "ROOT_MAX_STEPS = 13"))
    assert fingerprint("_depth.py", tmp_path) != fingerprint("_depth.py")
    edited.write_text(re.sub(r"^CALLS = \{.*?^\}\n", 'CALLS = {\n    "_jit.py": "changed",\n}\n', text, flags=re.S | re.M))
    assert edited.read_text() != text and fingerprint("_depth.py", tmp_path) == fingerprint("_depth.py")
