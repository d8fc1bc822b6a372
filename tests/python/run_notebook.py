"""Executes examples/notebooks/paper.ipynb for ctest (nbconvert --execute) into the build folder;
its own cells assert that its numbers are those of `perigran analyze`. Skipped, with the reason,
when nbconvert, ipykernel or matplotlib cannot be imported (probe.py)."""
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from probe import require  # noqa: E402

require([("nbconvert", "python3-nbconvert"), ("ipykernel", "python3-ipykernel"),
         ("matplotlib", "python3-matplotlib"), ("pandas", "python3-pandas"),
         ("xarray", "python3-xarray")])

notebook, out_dir = sys.argv[1], sys.argv[2]
os.makedirs(out_dir, exist_ok=True)
sys.exit(subprocess.call([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute",
                          "--ExecutePreprocessor.timeout=300", "--output-dir", out_dir,
                          notebook]))
