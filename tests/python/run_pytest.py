"""Runs python/tests with pytest for ctest, after probing what they need (probe.py): skipped, with
the reason, when pytest, pandas, xarray or numpy cannot be imported, or the module is not built."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from probe import require  # noqa: E402

require([("pytest", "python3-pytest"), ("pandas", "python3-pandas"),
         ("xarray", "python3-xarray"), ("numpy", "python3-numpy"),
         ("perigran", "none: build the module (pybind11-dev, python3-dev)")])

import pytest  # noqa: E402

sys.exit(pytest.main(["-q", "-p", "no:cacheprovider", *sys.argv[1:]]))
