"""Run the Examples sections of the public docstrings."""

import doctest
import importlib

import pytest

MODULES = [
    "cgkit.transform.vectors", "cgkit.transform.homogeneous", "cgkit.transform.transform2d",
    "cgkit.transform.transform3d", "cgkit.transform.rotation", "cgkit.transform.viewing",
    "cgkit.transform.camera",
]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0
