"""Sparse symmetric factorization with its inertia: solves and eigenvalue counts.

A factorization P A P^T = L D L^T without pivoting gives the inertia of A (Sylvester):
the number of negative entries of D is the number of negative eigenvalues, so the
negative pivots of H + s I count the eigenvalues of H below -s. One factorization thus
certifies a minimum (no eigenvalue below -tol) whatever the zero modes, and the same kind
serves the Newton solves.

Backends, by measurement (benchmarks/RESULTS.md; 2 cores, the jammed M0 packing tiled
2 x 2 and 7 x 7, H + 1e-8 s I):

| dof | QDLDL (AMD) factor / solve | SuperLU (COLAMD, symmetric mode) | CHOLMOD supernodal |
|---|---|---|---|
| 16,384 | 0.11 s / 0.9 ms, fill 2.6e5 | 0.25 s / 27 ms, fill 1.2e6 | 0.08 s / 5.5 ms |
| 200,704 | 4.6 s / 0.10 s, fill 4.2e6 | 6.9 s / 0.19 s, fill 2.0e7 | 2.3 s / 0.12 s |

QDLDL (the ``qdldl`` wheel, from the OSQP project) is the default: LDL^T with an AMD
ordering, so it reports the inertia directly, with the least fill and the fastest solves
(the Lanczos iteration of :mod:`.certify` is mostly solves). CHOLMOD is faster to factor
at 2e5 but its supernodal Cholesky gives no inertia and scikit-sparse 0.5 does not build
against Debian 12's SuiteSparse; SuperLU (``scipy.sparse.linalg.splu`` with diagonal
pivots in symmetric mode, where U = D L^T) is the fallback when ``qdldl`` is missing.
SuperLU's ``MMD_AT_PLUS_A`` ordering took 504 s at 2e5 dof: never used.
"""

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import splu

try:
    import qdldl
except ImportError:  # pragma: no cover - the fallback is tested by forcing it
    qdldl = None


class SymmetricFactor:
    """LDL^T of a symmetric sparse matrix shifted by ``shift`` I, with its inertia.

    Parameters
    ----------
    matrix : scipy.sparse matrix, shape (n, n)
        Symmetric.
    shift : float
        Added to the diagonal.
    backend : {"qdldl", "superlu"}, optional
        QDLDL where installed, else SuperLU (also where QDLDL fails: a zero pivot).

    Attributes
    ----------
    negative : int or None
        Eigenvalues of ``matrix + shift I`` below 0 (negative pivots); None when the
        factorization pivoted off the diagonal and the count is not the inertia.
    singular : bool
        A pivot is exactly zero (or the factorization failed).
    """

    def __init__(self, matrix, shift=0.0, backend=None):
        n = matrix.shape[0]
        shifted = (matrix + shift * sp.eye(n, format="csc")).tocsc()
        self.shift = float(shift)
        self.backend = backend or ("qdldl" if qdldl is not None else "superlu")
        if self.backend == "qdldl":
            try:
                self._solver = qdldl.Solver(shifted)
            except (ValueError, RuntimeError):  # a zero pivot, or no stored diagonal entry
                self.backend = "superlu"
        if self.backend == "qdldl":
            pivots = self._solver.factors()[1]
            self.negative = int(np.sum(pivots < 0))
            self.singular = bool(np.any(pivots == 0) or not np.all(np.isfinite(pivots)))
        elif self.backend == "superlu":
            self._solver = splu(shifted, permc_spec="COLAMD", diag_pivot_thresh=0.0,
                                options={"SymmetricMode": True, "Equil": False})
            symmetric = np.array_equal(self._solver.perm_r, self._solver.perm_c)
            pivots = self._solver.U.diagonal()
            self.negative = int(np.sum(pivots < 0)) if symmetric else None
            self.singular = bool(np.any(pivots == 0))
        else:
            raise ValueError(f"backend must be 'qdldl' or 'superlu', got {backend!r}")

    def solve(self, b):
        """x with (matrix + shift I) x = b; b of shape (n,)."""
        return self._solver.solve(np.ascontiguousarray(b, dtype=float))


class PatternFactor:
    """Repeated LDL^T factorizations of shifted matrices that share one sparsity pattern.

    QDLDL orders (AMD) and builds the elimination tree on the first matrix of a pattern
    and only refactors numerically on the next ones (``qdldl.Solver.update``): at 5,000
    dof 1.5 ms against 5.4 ms for a new factorization. Without ``qdldl`` every call is a
    new :class:`SymmetricFactor` (SuperLU).

    Attributes
    ----------
    negative : int or None
        Negative pivots of the last factorization (its inertia, as in
        :class:`SymmetricFactor`).
    singular : bool
    """

    def __init__(self):
        self._pattern = None
        self._solver = None
        self.negative, self.singular = None, True

    def factor(self, upper, shift, diagonal, pattern):
        """Factor ``upper`` + ``shift`` I.

        Parameters
        ----------
        upper : scipy.sparse.csc_matrix, shape (n, n)
            Upper triangle (diagonal included) of a symmetric matrix; explicit zeros are
            part of the pattern.
        shift : float
        diagonal : ndarray of int, shape (n,)
            Positions of the diagonal entries in ``upper.data``.
        pattern : hashable
            Equal for two calls exactly when their patterns are equal.
        """
        shifted = upper.copy()
        shifted.data[diagonal] += shift
        if qdldl is None:
            full = shifted + sp.triu(shifted, k=1, format="csc").T
            fallback = SymmetricFactor(full, 0.0, backend="superlu")
            self._solver, self._pattern = fallback, None
            self.negative, self.singular = fallback.negative, fallback.singular
            return
        try:
            if pattern == self._pattern:
                self._solver.update(shifted, upper=True)
            else:
                self._solver = qdldl.Solver(shifted, upper=True)
                self._pattern = pattern
        except (ValueError, RuntimeError):  # a zero pivot: the next pattern starts anew
            self._pattern, self.negative, self.singular = None, None, True
            return
        pivots = self._solver.factors()[1]
        self.negative = int(np.sum(pivots < 0))
        self.singular = bool(np.any(pivots == 0) or not np.all(np.isfinite(pivots)))

    def solve(self, b):
        """x with (matrix + shift I) x = b for the last factorization; b of shape (n,)."""
        return self._solver.solve(np.ascontiguousarray(b, dtype=float))
