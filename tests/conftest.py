"""Make `tests.support` importable from every test (the repository root on sys.path), and
keep BLAS single-threaded: the tests' matrices are small, and on a 2-core CI machine
OpenBLAS's threads only compete (set before numpy is first imported)."""
import os
import sys
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

_ROOT = str(Path(__file__).resolve().parent.parent)
if _ROOT not in sys.path:
    sys.path.insert(0, _ROOT)
