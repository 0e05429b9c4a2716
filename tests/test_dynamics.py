"""2-D Langevin dynamics: z stays exactly 0 and the kinetic temperature is T."""

import dataclasses

import numpy as np
import openmm
import pytest

from openmm_rings import Assembly, dynamics
from openmm_rings.dynamics import equilibrate, langevin_context


def test_equilibrate_keeps_z_zero_and_rings_intact():
    assembly = Assembly.generate("M0", n_rings=4, mean_monomers=12, seed=2)
    positions = equilibrate(assembly, assembly.positions, assembly.box_length, 2.0,
                            seed=5, platform_name="Reference").positions
    assert np.all(positions[:, 2] == 0.0)
    assert not np.array_equal(positions, assembly.positions)
    assert np.all((positions[:, :2] >= 0) & (positions[:, :2] < assembly.box_length))
    assert np.isfinite(assembly.evaluate(positions).energy)


def test_same_seed_same_trajectory():
    assembly = Assembly.generate("M0", n_rings=4, mean_monomers=12, seed=2)
    runs = [equilibrate(assembly, assembly.positions, assembly.box_length, 0.5, seed=s,
                        platform_name="Reference").positions for s in (7, 7, 8)]
    np.testing.assert_array_equal(runs[0], runs[1])
    assert not np.array_equal(runs[0], runs[2])


def test_same_seed_same_trajectory_on_the_cpu_platform(monkeypatch):
    """The CPU platform repeats a run bit for bit on one thread, the default
    (platform.cpu_threads); on two threads these 2,500 monomers part within 200 steps
    (by 1e-11 to 4e-8 sigma in three tries on the 2-core machine)."""
    monkeypatch.delenv("OPENMM_CPU_THREADS", raising=False)
    assembly = Assembly.generate("M0", n_rings=25, mean_monomers=100, seed=3,
                                 packing_fraction=0.6, placement="random")
    runs = [equilibrate(assembly, assembly.positions, assembly.box_length, 1.0, seed=3,
                        platform_name="CPU").positions for _ in range(2)]
    np.testing.assert_array_equal(runs[0], runs[1])


def test_kinetic_temperature_matches_target():
    """Equipartition in 2-D: <v_x^2> = <v_y^2> = kT / m; v_z stays 0. Tolerance 5 %."""
    temperature = 1.3
    assembly = Assembly.generate("M0", n_rings=4, mean_monomers=12, seed=2)
    context, integrator = langevin_context(
        assembly.to_openmm(), assembly.positions, np.zeros((assembly.n_monomers, 3)),
        assembly.box_length, temperature, 5.0, 0.005, 4, "Reference")
    integrator.step(400)
    samples = []
    for _ in range(200):
        integrator.step(10)
        state = context.getState(getVelocities=True, getPositions=True)
        samples.append(state.getVelocities(asNumpy=True).value_in_unit(
            openmm.unit.nanometer / openmm.unit.picosecond))
        assert np.all(state.getPositions(asNumpy=True)._value[:, 2] == 0.0)
    v = np.array(samples)
    assert np.all(v[:, :, 2] == 0.0)
    assert np.mean(v[:, :, :2] ** 2) == pytest.approx(temperature, rel=0.05)


def test_runs_until_the_ring_centres_have_travelled():
    """With center_travel the dynamics go on, an interval at a time, until the rms centre
    displacement reaches that many ring diameters; the record says how far they went,
    and the final state is the one after the last interval."""
    assembly = Assembly.generate("M0", n_rings=4, mean_monomers=12, packing_fraction=0.2,
                                 seed=2)
    fixed = equilibrate(assembly, assembly.positions, assembly.box_length, 1.0, seed=3,
                        friction=0.2, platform_name="Reference")
    assert fixed.reached and fixed.steps == 200 and fixed.center_travel == 0.0
    run = equilibrate(assembly, assembly.positions, assembly.box_length, 1.0, seed=3,
                      friction=0.2, platform_name="Reference", center_travel=0.3)
    assert run.reached and run.center_rms >= 0.3 * run.ring_diameter
    assert run.steps % 200 == 0 and run.duration == pytest.approx(run.steps * 0.005)
    assert run.steps > fixed.steps  # 0.3 diameters take more than one interval here
    short = equilibrate(assembly, assembly.positions, assembly.box_length, 1.0, seed=3,
                        friction=0.2, platform_name="Reference", center_travel=100.0,
                        max_duration=3.0)
    assert not short.reached and short.steps == 600
    assert set(short.record()) == {"duration", "steps", "center_rms", "ring_diameter",
                                   "center_travel", "reached", "platform", "wall_s",
                                   "platform_steps"}
    assert short.platform_steps == {"Reference": 600}


@pytest.mark.parametrize("travel, duration, segment, stored_at, total", [
    (100.0, 1.0, 400, [400, 800], 1000),  # intervals of 200 steps, 2 a segment, to the cap
    (100.0, 0.75, 400, [450], 900),  # intervals of 150: segments of 3 (450 steps)
    (0.0, 3.0, 200, [200, 400], 600),  # a fixed 600 steps, cut into segments of 200
    (0.0, 2.5, 200, [200, 400], 500),  # a fixed 500 steps: the last interval is 100
])
def test_an_equilibration_resumed_from_a_segment_repeats_the_uninterrupted_one(
    monkeypatch, travel, duration, segment, stored_at, total
):
    """Each segment runs in a Context of its own seeded from (seed, segment), so going
    on from a stored segment end gives the uninterrupted run's state bit for bit."""
    monkeypatch.setattr(dynamics, "SEGMENT_STEPS", segment)
    assembly = Assembly.generate("M0", n_rings=4, mean_monomers=12, packing_fraction=0.2,
                                 seed=2)
    kwargs = dict(friction=0.2, seed=3, platform_name="Reference", center_travel=travel,
                  max_duration=5.0)
    stored = []
    whole = equilibrate(assembly, assembly.positions, assembly.box_length, duration,
                        checkpoint=stored.append, **kwargs)
    assert [s.steps for s in stored] == stored_at
    assert whole.steps == total and whole.reached == (travel == 0)
    assert stored[0].segment_steps == dynamics.segment_steps(duration, 0.005, travel)
    again = []
    resumed = equilibrate(assembly, assembly.positions, assembly.box_length, duration,
                          resume=stored[0], checkpoint=again.append, **kwargs)
    assert [s.steps for s in again] == stored_at[1:]
    for later, first in zip(again, stored[1:], strict=True):
        assert np.array_equal(later.positions, first.positions)
        assert np.array_equal(later.velocities, first.velocities)
    assert np.array_equal(resumed.positions, whole.positions)
    assert (resumed.steps, resumed.center_rms) == (whole.steps, whole.center_rms)
    assert resumed.wall_s > stored[0].wall_s  # the wall time adds up over the processes
    # A later change of SEGMENT_STEPS does not move a resumed run's segments (or seeds).
    monkeypatch.setattr(dynamics, "SEGMENT_STEPS", 10**9)
    late = equilibrate(assembly, assembly.positions, assembly.box_length, duration,
                       resume=stored[0], **kwargs)
    assert np.array_equal(late.positions, whole.positions)
    assert stored[0].platform == "Reference"
    assert [s.platform_steps for s in stored] == [{"Reference": n} for n in stored_at]
    assert resumed.platform_steps == whole.platform_steps == {"Reference": total}
    # A run that changes platform keeps both in its record, each with its steps;
    # a state stored before the history was kept credits its steps to its platform.
    first = stored[0].steps
    for moved in (dataclasses.replace(stored[0], platform="CUDA", platform_steps={"CUDA": first}),
                  dataclasses.replace(stored[0], platform="CUDA", platform_steps={})):
        with pytest.warns(UserWarning, match="stored on CUDA goes on on Reference"):
            mixed = equilibrate(assembly, assembly.positions, assembly.box_length, duration,
                                resume=moved, **kwargs)
        assert mixed.platform == "Reference"
        assert mixed.platform_steps == {"CUDA": first, "Reference": total - first}
    # A state that is no segment end of this run is refused.
    odd = dataclasses.replace(stored[0], steps=stored[0].steps + 1)
    with pytest.raises(ValueError, match="not a segment end"):
        equilibrate(assembly, assembly.positions, assembly.box_length, duration,
                    resume=odd, **kwargs)
    # Segment 0 keeps the run's own seed (a short run is what it was before segments);
    # the others get seeds of their own, never 0 (OpenMM's 'choose at random').
    seeds = [dynamics._segment_seed(3, k) for k in range(50)]
    assert seeds[0] == 3 and len(set(seeds)) == 50 and 0 < min(seeds) and max(seeds) < 2**31
    assert dynamics._segment_seed(0, 0) != 0 and dynamics._segment_seed(2**31, 0) != 0


def test_seed_0_repeats_too():
    assembly = Assembly.generate("M0", n_rings=4, mean_monomers=12, seed=2)
    runs = [equilibrate(assembly, assembly.positions, assembly.box_length, 0.5, seed=0,
                        platform_name="Reference").positions for _ in range(2)]
    np.testing.assert_array_equal(runs[0], runs[1])


def test_centre_displacement_and_diameter_against_constructed_values():
    """Rigid shifts (1, 0) and (0, 3) of two equal rings, less the mean drift (0.5, 1.5),
    are (0.5, -1.5) and (-0.5, 1.5): rms sqrt(0.5^2 + 1.5^2); a regular n-gon of circumradius R has
    R_g = R, so the diameter is 2 R."""
    assembly = Assembly.generate("M0", n_rings=2, mean_monomers=12, packing_fraction=0.1,
                                 seed=1)
    shift = np.zeros((assembly.n_monomers, 3))
    shift[assembly.ring_index == 0, 0] = 1.0
    shift[assembly.ring_index == 1, 1] = 3.0
    assert dynamics.center_rms(assembly, shift) == pytest.approx(np.sqrt(0.25 + 2.25))
    n, radius = 12, 2.5
    angle = 2 * np.pi * np.arange(n) / n
    ring = np.column_stack([radius * np.cos(angle) + 5, radius * np.sin(angle) + 0.5,
                            np.zeros(n)])
    one = Assembly.from_arrays([n], [10.0], 20.0, ring)
    assert dynamics.ring_diameter(one, ring % 20.0, 20.0) == pytest.approx(2 * radius)


def test_dynamics_platform_prefers_cuda_then_cpu():
    assert dynamics.dynamics_platform(["Reference", "CPU", "CUDA"]) == "CUDA"
    assert dynamics.dynamics_platform(["Reference", "CPU", "OpenCL"]) == "CPU"
    assert dynamics.dynamics_platform(["Reference", "OpenCL"]) == "OpenCL"
