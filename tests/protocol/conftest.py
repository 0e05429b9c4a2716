"""Tiny protocols for runner tests (Reference platform: deterministic, no device)."""

import textwrap

import pytest

TINY = textwrap.dedent("""\
    name: tiny
    system: {parameter_set: M0, n_rings: 4, mean_monomers: 12, seed: 1}
    initial: {equilibration_time: 1.0, placement: lattice}
    step: {alpha: 0.99, platform: Reference}
    schedule:
      - to: 0.60
      - repeat: 2
        legs: [{to: 0.5}, {to: 0.6}]
    output: {every: 5, densities: [0.55], checkpoint_every: 4}
    """)


@pytest.fixture
def tiny_protocol(tmp_path):
    """Path of a protocol with 53 steps: a compression and two cycles of 4 rings."""
    path = tmp_path / "tiny.yaml"
    path.write_text(TINY)
    return path
