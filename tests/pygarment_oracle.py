"""pygarment (GarmentCode's own library, PyPI 2.0.2, MIT) as a test-only compatibility oracle.

Its wheel installs the top-level packages `pattern`, `garmentcode`, ... whose modules import
`pygarment.*`, and it lacks `pygarment/__init__.py` and `pygarment/data_config.py`. This shim registers
the `pygarment` name over the installed packages so that they import.
"""

from __future__ import annotations

import importlib
import sys
import types


def load_pygarment():
    """The `pygarment` package object, or raise ImportError when its wheel is not installed."""
    if "pygarment" in sys.modules and hasattr(sys.modules["pygarment"], "pattern"):
        return sys.modules["pygarment"]
    package = types.ModuleType("pygarment")
    package.__path__ = []  # a namespace: every submodule is registered below
    sys.modules["pygarment"] = package
    package.data_config = sys.modules["pygarment.data_config"] = types.ModuleType("pygarment.data_config")
    try:
        for name in ("pattern", "garmentcode"):
            module = importlib.import_module(name)
            sys.modules[f"pygarment.{name}"] = module
            setattr(package, name, module)
        for name in ("core", "utils", "rotation", "wrappers"):
            module = importlib.import_module(f"pattern.{name}")
            sys.modules[f"pygarment.pattern.{name}"] = module
    except ImportError:
        for key in [k for k in sys.modules if k == "pygarment" or k.startswith("pygarment.")]:
            del sys.modules[key]
        raise
    return package
