"""An independent audit of every column of observables.csv.

A short real run (8 K30 rings of 16 monomers, Reference platform, compressed through
jamming and decompressed a little, with a float64 frame per step) is re-evaluated from
its saved frames with code that shares nothing with the package: the files are read
with netCDF4 and numpy directly, and every number is recomputed here by brute force
from SPEC sections 1 and 5:

- energies and forces: all-pairs WCA (no exclusions), FENE on ring bonds, bending
  K (1 + cos theta) on every consecutive triple, written out term by term below;
- P: the pair virial sum r_ij . F_ij / (2 A) (the bending virial is zero: the angle
  energy is scale-free), and independently -dU/dA by a central finite difference of
  the energy under an affine dilation;
- Z: all monomer pairs of different rings, contact below 2^(1/6);
- phi: shoelace areas of rings unwrapped bond by bond; <a>, chi_a: gyration tensors;
- the bookkeeping columns from the protocol (L_j = L_0 alpha^j, the last step clipped).

Tolerances: energies, P and |F| to 1e-9 relative (+ 1e-10 absolute: the summation order
differs); P against -dU/dA to 1e-6 relative + 1e-6 absolute (finite-difference error of
a step h = 1e-6); Z exactly; phi and <a> to 1e-10 relative; chi_a to 1e-6 relative where
<a> > 1e-8 (below that, a is round-off of a circle and chi_a is noise).
"""

import textwrap

import netCDF4
import numpy as np
import pytest

from openmm_rings.cli import main

PROTOCOL = textwrap.dedent("""\
    name: audit
    system: {parameter_set: K30, n_rings: 8, mean_monomers: 16, seed: 3}
    initial: {equilibration_time: 1.0, placement: lattice}
    step: {alpha: 0.985, platform: Reference}
    schedule:
      - to: 0.58
      - to: 0.53
    output: {every: 1, turning_points: true}
    """)
ALPHA, TARGETS, FTOL = 0.985, (0.58, 0.53), 1e-7

EPS, SIGMA, K_FENE, R_FENE = 1.0, 1.0, 15.0, 1.5
R_CUT = 2.0 ** (1.0 / 6.0) * SIGMA


def _read_csv(path):
    """observables.csv as {column: list of strings}, with plain text parsing."""
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    rows = [line.split(",") for line in lines[1:]]
    return {name: [row[i] for row in rows] for i, name in enumerate(header)}


def _floats(values):
    return np.array([float(v) for v in values])


@pytest.fixture(scope="module")
def audited_run(tmp_path_factory):
    """The run, its table as text and its float64 frames, read without the package."""
    tmp = tmp_path_factory.mktemp("audit")
    (tmp / "p.yaml").write_text(PROTOCOL)
    out = tmp / "run"
    assert main(["run", str(tmp / "p.yaml"), "--out", str(out)]) == 0
    table = _read_csv(out / "observables.csv")
    with netCDF4.Dataset(out / "trajectory.nc") as ds:
        frames = {
            "positions": np.array(ds["positions"][:], dtype=np.float64),
            "box_length": np.array(ds["box_length"][:], dtype=np.float64),
            "step": np.array(ds["step"][:], dtype=int),
        }
    with np.load(out / "checkpoint.npz") as checkpoint:
        sizes = np.array(checkpoint["ring_sizes"])
        ring_k = np.array(checkpoint["ring_K"])
    return {"table": table, "frames": frames, "sizes": sizes, "ring_K": ring_k}


# ---- an independent float64 model (SPEC section 1) ------------------------------------


class Model:
    """Brute-force energies, forces and pair virial of the ring model."""

    def __init__(self, sizes, ring_k):
        self.sizes = np.asarray(sizes)
        self.ring = np.repeat(np.arange(len(sizes)), sizes)
        self.n = int(self.sizes.sum())
        bonds, triples, k_angle = [], [], []
        start = 0
        for size, k in zip(sizes, ring_k, strict=True):
            for i in range(size):
                a, b, c = start + i, start + (i + 1) % size, start + (i + 2) % size
                bonds.append((a, b))
                triples.append((a, b, c))
                k_angle.append(k)
            start += size
        self.bonds = np.array(bonds)
        self.triples = np.array(triples)
        self.k_angle = np.array(k_angle)
        self.iu, self.ju = np.triu_indices(self.n, k=1)

    @staticmethod
    def image(d, box):
        return d - box * np.round(d / box)

    def evaluate(self, xy, box):
        """Energies per term, forces (N, 2) and the pair virial W."""
        forces = np.zeros((self.n, 2))
        # WCA on every pair, bonded ones included.
        d = self.image(xy[self.iu] - xy[self.ju], box)
        r = np.hypot(d[:, 0], d[:, 1])
        near = r < R_CUT
        s6 = (SIGMA / r[near]) ** 6
        e_wca = np.sum(4 * EPS * (s6 * s6 - s6) + EPS)
        # -dU/dr / r, so that F_ij = coef * d_ij
        coef = 24 * EPS * (2 * s6 * s6 - s6) / r[near] ** 2
        f = coef[:, None] * d[near]
        np.add.at(forces, self.iu[near], f)
        np.add.at(forces, self.ju[near], -f)
        virial = np.sum(coef * r[near] ** 2)
        # FENE on ring bonds, no factor 1/2.
        i, j = self.bonds.T
        d = self.image(xy[i] - xy[j], box)
        r2 = np.sum(d * d, axis=1)
        x = r2 / (R_FENE * SIGMA) ** 2
        assert np.all(x < 1.0), "a bond beyond R_F"
        e_fene = np.sum(-EPS * K_FENE * R_FENE**2 * np.log(1.0 - x))
        coef = -2.0 * EPS * K_FENE / (1.0 - x)
        f = coef[:, None] * d
        np.add.at(forces, i, f)
        np.add.at(forces, j, -f)
        virial += np.sum(coef * r2)
        # Bending K (1 + cos theta) at the middle monomer of each triple.
        a, b, c = self.triples.T
        u = self.image(xy[a] - xy[b], box)
        v = self.image(xy[c] - xy[b], box)
        nu, nv = np.linalg.norm(u, axis=1), np.linalg.norm(v, axis=1)
        cos = np.sum(u * v, axis=1) / (nu * nv)
        e_bend = np.sum(self.k_angle * (1.0 + cos))
        fa = -self.k_angle[:, None] * (v / (nu * nv)[:, None] - (cos / nu**2)[:, None] * u)
        fc = -self.k_angle[:, None] * (u / (nu * nv)[:, None] - (cos / nv**2)[:, None] * v)
        np.add.at(forces, a, fa)
        np.add.at(forces, c, fc)
        np.add.at(forces, b, -(fa + fc))
        virial += np.sum(u * fa) + np.sum(v * fc)
        return {"wca": e_wca, "fene": e_fene, "bend": e_bend}, forces, virial

    def energy(self, xy, box):
        return sum(self.evaluate(xy, box)[0].values())

    def unwrapped_rings(self, xy, box):
        """Each ring's monomers made whole by walking its bonds with minimum images."""
        out, start = [], 0
        for size in self.sizes:
            ring = xy[start : start + size]
            steps = self.image(np.diff(ring, axis=0), box)
            out.append(ring[0] + np.vstack([[0.0, 0.0], np.cumsum(steps, axis=0)]))
            start += size
        return out

    def contacts(self, xy, box):
        """Set of ring pairs (i < j) with any monomer pair closer than 2^(1/6)."""
        pairs = set()
        for p in range(self.n):
            for q in range(p + 1, self.n):
                if self.ring[p] == self.ring[q]:
                    continue
                d = self.image(xy[p] - xy[q], box)
                if np.hypot(*d) < R_CUT:
                    pairs.add((self.ring[p], self.ring[q]))
        return pairs


def shoelace(ring):
    x, y = ring[:, 0], ring[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def asphericity(ring):
    d = ring - ring.mean(axis=0)
    s = d.T @ d / len(ring)
    tr, det = np.trace(s), np.linalg.det(s)
    gap2 = tr * tr - 4.0 * det  # (l1 - l2)^2
    return max(gap2, 0.0) / tr**2


# ---- the audit -------------------------------------------------------------------------


def recompute(run):
    """Every physics column recomputed per saved frame: {column: array}."""
    model = Model(run["sizes"], run["ring_K"])
    n_rings = len(run["sizes"])
    out = {k: [] for k in ("L", "rho", "P", "P_fd", "E", "E_wca", "E_fene", "E_bend")}
    out.update({k: [] for k in ("fnorm", "Z", "phi", "mean_a", "chi_a")})
    for xyz, box in zip(run["frames"]["positions"], run["frames"]["box_length"], strict=True):
        xy = xyz[:, :2]
        terms, forces, virial = model.evaluate(xy, box)
        area = box * box
        h = 1e-6
        up = model.energy(xy * (1 + h), box * (1 + h))
        down = model.energy(xy * (1 - h), box * (1 - h))
        out["P_fd"].append(-(up - down) / (2 * h) / (2 * area))
        out["P"].append(virial / (2 * area))
        out["E"].append(sum(terms.values()) / model.n)
        out["E_wca"].append(terms["wca"] / model.n)
        out["E_fene"].append(terms["fene"] / model.n)
        out["E_bend"].append(terms["bend"] / model.n)
        out["fnorm"].append(np.sqrt(np.sum(forces**2)))
        out["L"].append(box)
        out["rho"].append(model.n / area)
        out["Z"].append(2.0 * len(model.contacts(xy, box)) / n_rings)
        rings = model.unwrapped_rings(xy, box)
        out["phi"].append(sum(shoelace(r) for r in rings) / area)
        a = np.array([asphericity(r) for r in rings])
        out["mean_a"].append(a.mean())
        out["chi_a"].append(np.mean(a**2) / a.mean() ** 2 - 1.0 if a.mean() > 0 else np.nan)
    return {k: np.array(v) for k, v in out.items()}


def _check_close(name, got, want, rtol, atol):
    np.testing.assert_allclose(got, want, rtol=rtol, atol=atol, err_msg=f"column {name}")


KNOWN = (
    "step cycle leg direction rho L P E E_wca E_fene E_bend Z mean_a chi_a phi "
    "fnorm converged iterations force_evaluations wall_s newton_solves lambda_min"
).split()
PENDING = ()
"""Columns announced but not audited yet: only checked to be finite numbers."""


def test_every_column_is_known(audited_run):
    columns = list(audited_run["table"])
    unknown = [c for c in columns if c not in KNOWN and c not in PENDING]
    assert not unknown, f"observables.csv has columns this audit does not check: {unknown}"
    assert [c for c in columns if c in KNOWN] == KNOWN
    for name in PENDING:
        if name in audited_run["table"]:
            assert np.all(np.isfinite(_floats(audited_run["table"][name]))), name


def test_the_run_covers_jamming(audited_run):
    """The audit is only worth something if the run has unjammed and jammed states."""
    pressure = _floats(audited_run["table"]["P"])
    contacts = _floats(audited_run["table"]["Z"])
    assert pressure[0] < 1e-8 and pressure[-1] > 0.1
    assert len(set(contacts)) >= 3 and 0 < contacts.max() < len(audited_run["sizes"]) - 1 + 1e-12


def test_independent_model_forces_are_minus_its_energy_gradient(audited_run):
    """The test's own forces against central differences of the test's own energy."""
    model = Model(audited_run["sizes"], audited_run["ring_K"])
    xy = audited_run["frames"]["positions"][-1][:, :2].copy()
    box = audited_run["frames"]["box_length"][-1]
    xy += np.random.default_rng(0).normal(scale=0.01, size=xy.shape)
    _, forces, _ = model.evaluate(xy, box)
    h = 1e-6
    for atom in (0, 17, 100):
        for k in (0, 1):
            up, down = xy.copy(), xy.copy()
            up[atom, k] += h
            down[atom, k] -= h
            numeric = -(model.energy(up, box) - model.energy(down, box)) / (2 * h)
            assert forces[atom, k] == pytest.approx(numeric, rel=1e-5, abs=1e-5)


def test_physics_columns_match_an_independent_evaluation(audited_run):
    table, frames = audited_run["table"], audited_run["frames"]
    steps = frames["step"]
    n_rows = len(table["step"])
    assert np.array_equal(steps, np.arange(n_rows)), "expected one float64 frame per step"
    ours = recompute(audited_run)
    row = {name: _floats(table[name])[steps] for name in KNOWN if name not in ("converged",)}
    _check_close("L", row["L"], ours["L"], 0, 0)
    _check_close("rho", row["rho"], ours["rho"], 1e-14, 0)
    for name in ("E", "E_wca", "E_fene", "E_bend"):
        _check_close(name, row[name], ours[name], 1e-9, 1e-10)
    _check_close("P", row["P"], ours["P"], 1e-9, 1e-10)
    _check_close("P", row["P"], ours["P_fd"], 1e-6, 1e-6)
    _check_close("fnorm", row["fnorm"], ours["fnorm"], 1e-6, 1e-10)
    _check_close("Z", row["Z"], ours["Z"], 0, 0)
    _check_close("phi", row["phi"], ours["phi"], 1e-10, 0)
    _check_close("mean_a", row["mean_a"], ours["mean_a"], 1e-8, 1e-14)
    shaped = ours["mean_a"] > 1e-8
    assert shaped.sum() >= 5
    _check_close("chi_a", row["chi_a"][shaped], ours["chi_a"][shaped], 1e-6, 0)


def test_bookkeeping_columns_follow_the_protocol(audited_run):
    table = audited_run["table"]
    n_monomers = int(audited_run["sizes"].sum())
    step = np.array([int(v) for v in table["step"]])
    cycle = np.array([int(v) for v in table["cycle"]])
    leg = np.array([int(v) for v in table["leg"]])
    direction = np.array([int(v) for v in table["direction"]])
    box = _floats(table["L"])
    assert np.array_equal(step, np.arange(len(step)))
    # The initial state is step 0, outside any leg's motion; the compression is leg 0,
    # direction +1, cycle 1 (cycles count compressions); the decompression leg 1,
    # direction -1, still cycle 1.
    assert direction[0] == 0 and cycle[0] == 0 and leg[0] == 0
    turn = int(np.argmin(box))
    assert np.all(direction[1 : turn + 1] == 1) and np.all(leg[1 : turn + 1] == 0)
    assert np.all(direction[turn + 1 :] == -1) and np.all(leg[turn + 1 :] == 1)
    assert np.all(cycle[1:] == 1) and len(box) - turn > 2
    # L_j = L_0 alpha^j, each leg's last step clipped onto its target density.
    np.testing.assert_allclose(box[:turn], box[0] * ALPHA ** np.arange(turn), rtol=1e-12)
    assert n_monomers / box[turn] ** 2 == pytest.approx(TARGETS[0], rel=1e-12)
    assert n_monomers / box[-1] ** 2 == pytest.approx(TARGETS[1], rel=1e-12)
    ratio = box[1:] / box[:-1]
    assert np.all((ratio[:turn] >= ALPHA * (1 - 1e-12)) & (ratio[:turn] < 1))
    assert np.all((ratio[turn:] <= 1 / ALPHA * (1 + 1e-12)) & (ratio[turn:] > 1))
    # The minimizer's own columns: converged means fnorm < ftol; work is counted.
    converged = np.array([{"True": True, "False": False}[v] for v in table["converged"]])
    fnorm = _floats(table["fnorm"])
    assert np.array_equal(converged, fnorm < FTOL) and converged.all()
    iterations = np.array([int(v) for v in table["iterations"]])
    evaluations = np.array([int(v) for v in table["force_evaluations"]])
    solves = np.array([int(v) for v in table["newton_solves"]])
    # the default step on this CPU-sized system: trust-region Newton, no device phase
    assert np.all(solves >= 1) and np.all(iterations == 0) and np.all(evaluations == 0)
    wall = _floats(table["wall_s"])
    assert np.all(wall > 0) and np.all(wall < 120)


def _curvature_off_translations(model, xy, box, h=1e-5):
    """Lowest eigenvalue of the test model's Hessian apart from the two translations.

    The Hessian by central differences of the model's forces (error ~1e-5 of its largest
    entries); its lowest eigenvector off the two eigenvalues nearest 0 (the translations
    of a single jammed cluster) is then refined into a Rayleigh quotient from a second
    difference of the energy along it (error second order in the eigenvector's).
    """
    n = len(xy)
    hessian = np.zeros((2 * n, 2 * n))
    for k in range(2 * n):
        x = xy.copy()
        x[k // 2, k % 2] += h
        plus = model.evaluate(x, box)[1].ravel()
        x[k // 2, k % 2] -= 2 * h
        minus = model.evaluate(x, box)[1].ravel()
        hessian[:, k] = -(plus - minus) / (2 * h)
    values, vectors = np.linalg.eigh(0.5 * (hessian + hessian.T))
    keep = np.argsort(np.abs(values))[2:]
    lowest = keep[np.argmin(values[keep])]
    v = vectors[:, lowest].reshape(n, 2)
    step = 1e-3
    second = (model.energy(xy + step * v, box) - 2 * model.energy(xy, box)
              + model.energy(xy - step * v, box)) / step**2
    return second, values[lowest]


def test_lambda_min_is_the_lowest_curvature_of_jammed_states(audited_run):
    """lambda_min on the three most compressed (jammed, one cluster) frames equals the
    lowest curvature of the test's own model off the two translations: to 1e-5 relative
    against the Rayleigh quotient, and the raw finite-difference eigenvalue agrees to 1e-4
    (measured: 1e-7 to 5e-7 for both). Solves are counted as integers >= 0."""
    table, frames = audited_run["table"], audited_run["frames"]
    model = Model(audited_run["sizes"], audited_run["ring_K"])
    solves = [int(v) for v in table["newton_solves"]]
    assert min(solves) >= 0
    pressure = _floats(table["P"])
    lam = _floats(table["lambda_min"])
    row_of_step = {int(s): i for i, s in enumerate(table["step"])}
    jammed = [k for k, step in enumerate(frames["step"]) if pressure[row_of_step[step]] > 0.5]
    assert len(jammed) >= 3
    for k in sorted(jammed, key=lambda k: -pressure[row_of_step[frames["step"][k]]])[:3]:
        xy, box = frames["positions"][k][:, :2], frames["box_length"][k]
        quotient, raw = _curvature_off_translations(model, xy, box)
        got = lam[row_of_step[frames["step"][k]]]
        assert got > 0
        assert got == pytest.approx(quotient, rel=1e-5)
        assert got == pytest.approx(raw, rel=1e-4)
