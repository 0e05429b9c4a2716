"""Sparse symmetric factorization with its inertia: solves and eigenvalue counts.

SuperLU (``scipy.sparse.linalg.splu``) in symmetric mode with diagonal pivots and no
equilibration factors P A P^T = L U with U = D L^T, so the signs of U's diagonal are the
inertia of A (Sylvester): the number of negative pivots of H + s I is the number of
eigenvalues of H below -s. One factorization thus certifies a minimum (no eigenvalue
below -tol) whatever the zero modes, and serves the Newton solves.

Ordering (benchmarks/RESULTS.md, measured on 2 cores): ``MMD_AT_PLUS_A`` has the least
fill (N = 2048: 1.2e5 non-zeros against COLAMD's 2.4e5, 14 against 30 ms) but its
ordering time explodes with size (504 s at 2e5 degrees of freedom), where ``COLAMD``
takes 2.25 s; the switch is at :data:`MMD_LIMIT` degrees of freedom.
"""

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

MMD_LIMIT = 20000
"""Largest matrix (degrees of freedom) ordered by minimum degree on A^T + A."""


class SymmetricFactor:
    """Factorization of a symmetric sparse matrix shifted by ``shift`` I.

    Parameters
    ----------
    matrix : scipy.sparse matrix, shape (n, n)
        Symmetric.
    shift : float
        Added to the diagonal.

    Attributes
    ----------
    negative : int or None
        Eigenvalues of ``matrix + shift I`` below 0 (negative pivots); None when
        SuperLU pivoted off the diagonal and the count is not the inertia.
    """

    def __init__(self, matrix, shift=0.0):
        n = matrix.shape[0]
        shifted = (matrix + shift * sp.eye(n, format="csc")).tocsc()
        ordering = "MMD_AT_PLUS_A" if n <= MMD_LIMIT else "COLAMD"
        self._lu = splu(shifted, permc_spec=ordering, diag_pivot_thresh=0.0,
                        options={"SymmetricMode": True, "Equil": False})
        self.shift = float(shift)
        symmetric = np.array_equal(self._lu.perm_r, self._lu.perm_c)
        pivots = self._lu.U.diagonal()
        self.negative = int(np.sum(pivots < 0)) if symmetric else None
        self.singular = bool(np.any(pivots == 0))

    def solve(self, b):
        """x with (matrix + shift I) x = b; b shape (n,) or (n, k)."""
        return self._lu.solve(b)
