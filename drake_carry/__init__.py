"""drake_carry: a pro-active humanoid partner for carrying a table, on Drake.

Importing the package limits BLAS to one thread for the whole process (numpy's and
scipy's OpenBLAS, through `threadpoolctl`). This is deliberate and process-wide:

- Speed. The solvers work on small dense matrices (about 150-300 wide), for which BLAS
  threads only add overhead and, on a busy machine, spin: a 157 x 157 Cholesky
  factorisation measured 0.3 ms on one thread and 270 ms on two with the other core
  loaded.
- Same numbers everywhere. Threaded BLAS splits some sums between threads, so its
  results depend on the thread count (a 300 x 300 product and a 157 x 157 Cholesky
  differ in their last bits between one and two threads): with one thread, a run gives
  the same floats on any machine, whatever its cores.
- Why not scoped to the solver calls: they run from every layer (the NMPC, the 1 kHz
  whole-body QP, the table predictor, the IOC), and entering a `threadpool_limits`
  context measured 0.5 ms, half a control tick; the numbers computed between solver
  calls would then depend on the machine again.

An application embedding the package that wants threaded BLAS for its own work can
raise the limit after the import (`threadpoolctl.threadpool_limits(limits=n,
user_api="blas")`); the package's timings and its bit-for-bit reproducibility then no
longer hold. Only the BLAS libraries loaded here (numpy's and scipy's) are limited:
hence the imports below.
"""

import numpy  # noqa: F401  (loads its BLAS for the limit below)
import scipy.linalg  # noqa: F401  (loads its BLAS for the limit below)
from threadpoolctl import threadpool_limits

threadpool_limits(limits=1, user_api="blas")

__version__ = "0.1.0"
