"""Probes the Python modules a test needs before it trusts them (as tests/probe.h does for
programs): exit 77, which ctest counts as skipped, with the reason and the Debian package."""
import importlib
import sys


def require(modules):
    """modules: (module, Debian package) pairs; exits 77 naming the first that cannot be imported."""
    for module, package in modules:
        try:
            importlib.import_module(module)
        except ImportError as e:
            print(f"skipped: {module} cannot be imported ({e}); Debian: {package}, "
                  "scripts/install-deps installs it")
            sys.exit(77)
