"""The examples in the docstrings of the Python API run as written (doctest)."""

import doctest
import importlib
import warnings

import pytest

MODULES = ["touchdown.api._predict", "touchdown.api._invert", "touchdown.api._simulate", "touchdown.api._trade", "touchdown.api._catalog", "touchdown.workflows.common.scene", "touchdown.physics.quantities", "touchdown.physics.formulary"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the examples use catalogue analogues with assumed values
        failed, attempted = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert attempted > 0
    assert failed == 0
