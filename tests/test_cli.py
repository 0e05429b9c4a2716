"""The console entry point: the demo job and bad-input exit codes."""

from openmm_rings.cli import main


def test_demo_prints_energy_and_pressure(capsys):
    assert main(["demo", "--n-rings", "4", "--mean-monomers", "12", "--platform", "Reference"]) == 0
    out = capsys.readouterr().out
    assert "E / N" in out and "P" in out and "4 rings, 48 monomers" in out


def test_bad_input_exits_2_naming_the_field(capsys):
    assert main(["demo", "--n-rings", "0"]) == 2
    assert "n_rings" in capsys.readouterr().err
    assert main(["demo", "--system", "X9"]) == 2
    assert "M0" in capsys.readouterr().err
