"""The bending term K (1 + cos theta) at every angle (a, b, c) of a ring, K per angle.

theta is the interior angle at b between u = r_a - r_b and v = r_c - r_b (straight:
theta = pi, U = 0). With A = 1 / (|u| |v|) and c = u . v A,

    dc/du = A v - c u / |u|^2 = g_u,     dc/dv = A u - c v / |v|^2 = g_v,
    d^2c/du du^T = -A (u v^T + v u^T) / |u|^2 + 3 c u u^T / |u|^4 - c I / |u|^2,
    d^2c/du dv^T = A I - A u u^T / |u|^2 - A v v^T / |v|^2 + c u v^T / (|u|^2 |v|^2),

(and u <-> v for d^2c/dv dv^T). Since u = r_a - r_b and v = r_c - r_b, forces are
F_a = -K g_u, F_c = -K g_v, F_b = -(F_a + F_c), and the 6 x 6 Hessian block over
(r_a, r_b, r_c) is T^T (K d^2c) T with T = [[I, -I, 0], [0, -I, I]].
"""

from dataclasses import dataclass

import numpy as np

from openmm_rings.geometry import row_dot

EXPRESSION = "K*(1+cos(theta))"
"""OpenMM energy of one angle (``CustomAngleForce`` with the per-angle parameter K)."""


def _block(xx, xy, yx, yy):
    """A stack of 2 x 2 matrices, shape (M, 2, 2), from its four (M,) entries."""
    out = np.empty((len(xx), 2, 2))
    out[:, 0, 0], out[:, 0, 1], out[:, 1, 0], out[:, 1, 1] = xx, xy, yx, yy
    return out


def segment_term(j):
    """The bending term of a fused segment's monomer j (bond vectors u{j-1}, u{j}).

    In a segment u_i runs along the ring, so the interior angle has
    cos theta = -u_{j-1} . u_j / (|u_{j-1}| |u_j|).

    Returns
    -------
    term : str
    definitions : list of str
    """
    return (f"K{j}*(1 - (ux{j - 1}*ux{j} + uy{j - 1}*uy{j})/sqrt(q{j - 1}*q{j}))", [])


@dataclass(frozen=True, eq=False)
class AngleTerms:
    """The bending term evaluated on every angle, reduced units.

    Attributes
    ----------
    angles : ndarray of int, shape (M, 3)
        Monomers (a, b, c), b the vertex.
    u, v : ndarray, shape (M, 2)
        Minimum-image r_a - r_b and r_c - r_b.
    K : ndarray, shape (M,)
    """

    angles: np.ndarray
    u: np.ndarray
    v: np.ndarray
    K: np.ndarray

    @property
    def _norms(self):
        uu = row_dot(self.u, self.u)
        vv = row_dot(self.v, self.v)
        a = 1.0 / np.sqrt(uu * vv)
        return uu, vv, a, row_dot(self.u, self.v) * a

    def energy(self):
        """U of each angle, shape (M,)."""
        return self.K * (1.0 + self._norms[3])

    def forces(self):
        """F_a and F_c of each angle, each shape (M, 2) (F_b = -(F_a + F_c))."""
        uu, vv, a, c = self._norms
        g_u = a[:, None] * self.v - (c / uu)[:, None] * self.u
        g_v = a[:, None] * self.u - (c / vv)[:, None] * self.v
        return -self.K[:, None] * g_u, -self.K[:, None] * g_v

    def energy_change(self, du, dv):
        """U(u + du, v + dv) - U(u, v) of each angle, shape (M,), accurate to rounding of
        the change itself: with n = |u| |v|,
        dc = d(u . v) / n1 - (u . v) dn / (n0 n1), dn = d(n^2) / (n0 + n1), every
        difference formed from du and dv rather than from two cosines.

        Parameters
        ----------
        du, dv : ndarray, shape (M, 2)
            Changes of u = r_a - r_b and v = r_c - r_b.
        """
        u, v = self.u, self.v
        uu, vv = row_dot(u, u), row_dot(v, v)
        duu = 2.0 * row_dot(u, du) + row_dot(du, du)
        dvv = 2.0 * row_dot(v, dv) + row_dot(dv, dv)
        duv = row_dot(u, dv) + row_dot(du, v) + row_dot(du, dv)
        n0 = np.sqrt(uu * vv)
        n1 = np.sqrt((uu + duu) * (vv + dvv))
        dn = (duu * vv + uu * dvv + duu * dvv) / (n0 + n1)
        return self.K * (duv / n1 - row_dot(u, v) * dn / (n0 * n1))

    def virials(self):
        """(r_a - r_b) . F_a + (r_c - r_b) . F_c of each angle, shape (M,)."""
        f_a, f_c = self.forces()
        return row_dot(self.u, f_a) + row_dot(self.v, f_c)

    def hessian_pairs(self):
        """The 2 x 2 blocks of the Hessian over (r_a, r_b, r_c), by monomer pair.

        With H_uu, H_uv, H_vv the blocks of K d^2c over (u, v), T^T H T gives
        (a, a) = H_uu, (c, c) = H_vv, (a, c) = H_uv, (a, b) = -(H_uu + H_uv),
        (c, b) = -(H_vu + H_vv), (b, b) = H_uu + H_uv + H_vu + H_vv, and the transposes.

        Returns
        -------
        dict of (int, int) to ndarray, shape (M, 2, 2)
            Keys (p, q) with p, q in 0, 1, 2 for a, b, c: all nine.
        """
        uu, vv, a, c = self._norms
        ux, uy, vx, vy = self.u[:, 0], self.u[:, 1], self.v[:, 0], self.v[:, 1]
        k = self.K
        # Component by component on (M,) arrays: 1.5x faster than products of (M, 2, 2)
        # stacks at 10^4 angles (the trust stage assembles a Hessian per accepted step).
        sym = (2.0 * ux * vx, ux * vy + uy * vx, 2.0 * uy * vy)  # u v^T + v u^T

        def own(wx, wy, ww):
            """H_uu (w = u) or H_vv (w = v): k (-a sym / ww + 3 c w w^T / ww^2 - c I / ww)."""
            p, q, r = -k * a / ww, 3.0 * k * c / ww**2, -k * c / ww
            xy = p * sym[1] + q * wx * wy
            return _block(p * sym[0] + q * wx * wx + r, xy, xy, p * sym[2] + q * wy * wy + r)

        h_uu, h_vv = own(ux, uy, uu), own(vx, vy, vv)
        ka, kc = k * a, k * c / (uu * vv)
        cu, cv = ka / uu, ka / vv
        cross = -cu * ux * uy - cv * vx * vy
        h_uv = _block(ka - cu * ux * ux - cv * vx * vx + kc * ux * vx, cross + kc * ux * vy,
                      cross + kc * uy * vx, ka - cu * uy * uy - cv * vy * vy + kc * uy * vy)
        h_vu = np.swapaxes(h_uv, 1, 2)
        ab, cb = -(h_uu + h_uv), -(h_vu + h_vv)
        blocks = {(0, 0): h_uu, (2, 2): h_vv, (0, 2): h_uv, (2, 0): h_vu,
                  (0, 1): ab, (1, 0): np.swapaxes(ab, 1, 2),
                  (2, 1): cb, (1, 2): np.swapaxes(cb, 1, 2),
                  (1, 1): h_uu + h_uv + h_vu + h_vv}
        return blocks

    def hessian_blocks(self):
        """6 x 6 blocks over (x_a, y_a, x_b, y_b, x_c, y_c), shape (M, 6, 6)."""
        full = np.zeros((len(self.u), 3, 2, 3, 2))
        for (p, q), block in self.hessian_pairs().items():
            full[:, p, :, q, :] = block
        return full.reshape(len(self.u), 6, 6)
