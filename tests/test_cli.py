"""The console entry point: the demo job and bad-input exit codes."""

import subprocess
import sys

import numpy as np
import pytest

from openmm_rings.cli import main


def _demo_values(out):
    """The demo's header line and {label: [numbers]} of its table."""
    lines = out.splitlines()
    values = {}
    for line in lines[2:]:
        tokens = line.split()
        numbers = []
        while tokens:
            try:
                numbers.insert(0, float(tokens[-1]))
            except ValueError:
                break
            tokens.pop()
        values[" ".join(tokens)] = numbers
    return lines[0], values


def test_demo_prints_the_energies_of_regular_polygons(capsys):
    """Every printed number against the model by hand (SPEC section 1).

    The demo's rings are regular 12-gons, all bonds of one length b: E_bend / N is
    K (1 - cos(2 pi / 12)) whatever b is; b follows from E_fene / N; then E_wca / N is
    the bonded pair's WCA at b (next-nearest monomers sit 1.86 apart, beyond the cut);
    by symmetry no monomer feels a net force; P is the bond virial N b f(b) / (2 L^2).
    """
    assert main(["demo", "--n-rings", "4", "--mean-monomers", "12", "--platform", "Reference"]) == 0
    header, values = _demo_values(capsys.readouterr().out)
    assert header.startswith("system M0: 4 rings, 48 monomers, L = ")
    box = float(header.split("L = ")[1].split(",")[0])
    rho = float(header.split("rho = ")[1].split()[0])
    assert rho == pytest.approx(48 / box**2, abs=1e-5)  # printed to 5 decimals
    k_bend, k_fene, r_fene = 100.0, 15.0, 1.5
    b = r_fene * np.sqrt(1.0 - np.exp(-values["E_fene / N"][0] / (k_fene * r_fene**2)))
    assert 0.9 < b < 1.0
    s6 = b**-6
    expected = {
        "E_bend / N": k_bend * (1.0 - np.cos(2.0 * np.pi / 12)),
        "E_wca / N": 4.0 * (s6 * s6 - s6) + 1.0,
    }
    expected["E / N"] = expected["E_bend / N"] + expected["E_wca / N"] + values["E_fene / N"][0]
    # tolerance: 12 printed decimals
    for label, value in expected.items():
        assert values[label] == pytest.approx([value, value], abs=2e-12), label
    assert values["E_fene / N"][0] == pytest.approx(values["E_fene / N"][1], abs=1e-12)
    assert max(values["|F|_2"]) < 1e-9
    tension = 24.0 * (2.0 * s6 * s6 - s6) / b - 2.0 * k_fene * b / (1.0 - (b / r_fene) ** 2)
    # tolerance: b comes from a 12-decimal energy; the bond force's slope is ~ 500
    assert values["P"][0] == pytest.approx(48 * b * tension / (2 * box**2), abs=1e-8)


def test_bad_input_exits_2_naming_the_field(capsys):
    assert main(["demo", "--n-rings", "0"]) == 2
    assert "n_rings" in capsys.readouterr().err
    assert main(["demo", "--system", "X9"]) == 2
    assert "M0" in capsys.readouterr().err


def test_a_reader_that_goes_away_ends_the_command_without_a_traceback():
    # `openmm-rings status DIR | head`: the pipe closes while the command still prints
    code = ("import sys, openmm_rings.cli as cli\n"
            "cli._status = lambda args: [print('x' * 100) for _ in range(10**5)] and 0\n"
            "sys.exit(cli.main(['status', '.']))\n")
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE)
    proc.stdout.readline()
    proc.stdout.close()
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == 1
    assert "Traceback" not in err and "BrokenPipeError" not in err
