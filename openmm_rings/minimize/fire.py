"""FIRE 2.0 (Guenole et al., Comput. Mater. Sci. 175, 109584, 2020) as one CustomIntegrator.

Semi-implicit Euler with unit masses, the initial delay and the half step back on
P = F . v <= 0; the paper's stop after N_neg,max uphill steps is left to the
iteration budget. Per iteration: one force evaluation, two ``computeSum`` (|F|^2 with
the Verlet test, and P) and one fused per-DOF kernel for the velocity kick, the
mixing v <- (1 - a) v + a |v| F / |F| and the position update. |v|^2 is carried
algebraically from P and |F|^2 instead of being summed:

    v' = k v + dt F                  (k = 0 after P <= 0, else 1)
    |v'|^2 = k |v|^2 + 2 k dt P + dt^2 |F|^2,   v' . F = k P + dt |F|^2
    |v_new|^2 = (1 - a)^2 |v'|^2 + 2 a (1 - a) |v'| (v' . F) / |F| + a^2 |v'|^2

The stiff FENE + WCA bonds bound the timestep (benchmarks/RESULTS.md): dt_max ~ 0.02 or less
(0.03 needs 30 times the iterations). Defaults differ from the paper's in n_delay (5,
not 20) and alpha_start (0.1, not 0.25): on N = 2048 past jamming they take 24 % fewer
iterations over eight consecutive steps (benchmarks/RESULTS.md).
"""

from openmm_rings.minimize.integrator import DeviceMinimizer


class FireMinimizer(DeviceMinimizer):
    """FIRE 2.0 minimizer (force-only; z masked).

    Parameters
    ----------
    energy_scale : float
        Factor the System's energies were multiplied by.
    dt_start : float
        Initial timestep (reduced time units).
    dt_max : float
        Largest timestep.
    dt_min : float, optional
        Smallest timestep; ``0.02 * dt_start`` by default.
    n_delay : int
        Iterations with P > 0 before the timestep may grow (and, at the start, before
        it may shrink). The paper uses 20.
    f_inc, f_dec : float
        Timestep growth and shrink factors.
    alpha_start, f_alpha : float
        Initial mixing parameter (the paper uses 0.25) and its decay factor.
    """

    name = "fire"

    def __init__(self, energy_scale=1.0, dt_start=0.002, dt_max=0.02, dt_min=None, n_delay=5,
                 f_inc=1.1, f_dec=0.5, alpha_start=0.1, f_alpha=0.99):
        if not 0 < dt_start <= dt_max:
            raise ValueError(f"need 0 < dt_start <= dt_max, got {dt_start}, {dt_max}")
        scale = float(energy_scale) ** -0.5
        self.parameters = {
            "dt_start": dt_start * scale, "dt_max": dt_max * scale,
            "dt_min": (0.02 * dt_start if dt_min is None else dt_min) * scale,
            "n_delay": n_delay, "f_inc": f_inc, "f_dec": f_dec,
            "alpha_start": alpha_start, "f_alpha": f_alpha,
        }
        super().__init__(energy_scale)

    def _add_variables(self):
        for name, value in self.parameters.items():
            self.addGlobalVariable(name, value)
        for name in ("tstep", "alpha", "npos", "p", "keep", "grow", "shrink", "vnorm2",
                     "vk2", "vkf", "cmix", "back"):
            self.addGlobalVariable(name, 0.0)
        self.addPerDofVariable("vold", 0.0)

    def _reset(self):
        self.setGlobalVariableByName("tstep", self.parameters["dt_start"])
        self.setGlobalVariableByName("alpha", self.parameters["alpha_start"])
        self.setGlobalVariableByName("npos", 0)
        self.setGlobalVariableByName("vnorm2", 0)

    def _add_iteration(self):
        self._add_force_norm()
        self.beginIfBlock("status = 0")
        self.addComputeSum("p", "f*v")
        g = self.addComputeGlobal
        g("keep", "(1 - step(-p))*(1 - fresh)")
        g("npos", "keep*(npos + 1)")
        g("grow", "keep*step(npos - n_delay - 0.5)")
        g("shrink", "(1 - keep)*step(iteration - n_delay + 0.5)")
        g("tstep", "select(grow, min(tstep*f_inc, dt_max),"
                   " select(shrink*step(tstep*f_dec - dt_min), tstep*f_dec, tstep))")
        g("alpha", "select(grow, alpha*f_alpha, select(shrink, alpha_start, alpha))")
        g("back", "(1 - keep)*(1 - fresh)*0.5*tstep")
        g("vk2", "keep*(vnorm2 + 2*tstep*p) + tstep^2*fnorm2")
        g("vkf", "keep*p + tstep*fnorm2")
        g("cmix", "alpha*sqrt(vk2/fnorm2)")
        g("vnorm2", "(1 - alpha)^2*vk2 + 2*(1 - alpha)*cmix*vkf + cmix^2*fnorm2")
        self.addComputePerDof("vold", "v")
        self.addComputePerDof("v", "mask*((1 - alpha)*(keep*v + tstep*f) + cmix*f)")
        self.addComputePerDof("x", "x + tstep*v - back*vold")
        g("xmoved", "1")
        self._add_counters()
        self.endBlock()
