"""drake_carry: a pro-active humanoid partner for carrying a table, on Drake."""

import numpy  # noqa: F401  (loads its BLAS for the limit below)
import scipy.linalg  # noqa: F401  (loads its BLAS for the limit below)
from threadpoolctl import threadpool_limits

# The solvers work on small dense matrices (about 150-300 wide), for which BLAS threads
# only add overhead and, on a busy machine, spin: a 157 x 157 Cholesky factorisation
# measured 0.3 ms on one thread and 270 ms on two with the other core loaded. The BLAS
# libraries must be loaded (numpy's and scipy's) for the limit to reach them.
threadpool_limits(limits=1, user_api="blas")

__version__ = "0.1.0"
