"""Sweep files: expansion into runs, names, seeds, and bad input."""

import textwrap

import pytest

from openmm_rings import ParameterError
from openmm_rings.sweep import load_sweep

BASE = textwrap.dedent("""\
    name: base
    system: {parameter_set: M0, n_rings: 4, mean_monomers: 12}
    step: {alpha: 0.99, platform: Reference}
    schedule: [{to: ${rho_t}}, {to: 0.5}]
    """)


def _files(tmp_path, sweep):
    (tmp_path / "base.yaml").write_text(BASE)
    path = tmp_path / "sweep.yaml"
    path.write_text(textwrap.dedent(sweep))
    return path


def test_product_of_axes_with_aliases_paths_and_templates(tmp_path):
    sweep = load_sweep(
        _files(
            tmp_path,
            """\
        base: base.yaml
        axes: {system: [M0, K30], seed: [1, 2], rho_t: [0.6, 0.65], step.alpha: [0.98]}
        """,
        )
    )
    assert len(sweep.runs) == 8
    run = sweep.runs[0]
    assert run.name == "system-M0_seed-1_rho_t-0.6_step-alpha-0.98"
    assert run.protocol["system"]["parameter_set"] == "M0"
    assert run.protocol["system"]["seed"] == 1
    assert run.protocol["schedule"][0] == {"to": 0.6}
    assert run.protocol["step"]["alpha"] == 0.98
    assert len({r.name for r in sweep.runs}) == 8


def test_zip_pairs_axes(tmp_path):
    sweep = load_sweep(
        _files(
            tmp_path,
            """\
        base: base.yaml
        combine: zip
        axes: {seed: [1, 2, 3], rho_t: [0.6, 0.62, 0.64]}
        """,
        )
    )
    assert [(r.parameters["seed"], r.parameters["rho_t"]) for r in sweep.runs] == [
        (1, 0.6),
        (2, 0.62),
        (3, 0.64),
    ]


def test_seed_without_axis_is_stable_per_run(tmp_path):
    path = _files(tmp_path, "base: base.yaml\naxes: {rho_t: [0.6, 0.62]}\n")
    first, second = load_sweep(path), load_sweep(path)
    seeds = [r.protocol["system"]["seed"] for r in first.runs]
    assert seeds == [r.protocol["system"]["seed"] for r in second.runs]
    assert seeds[0] != seeds[1]


@pytest.mark.parametrize(
    ("sweep", "field"),
    [
        ("base: base.yaml\naxes: {seed: [1]}\ncolour: red\n", "colour"),
        ("base: nothere.yaml\naxes: {seed: [1]}\n", "base"),
        ("base: base.yaml\naxes: {seed: []}\n", "axes.seed"),
        ("base: base.yaml\naxes: {seed: [1, 1], rho_t: [0.6]}\n", "axes"),
        ("base: base.yaml\naxes: {seed: [1]}\n", "base"),
        (
            "base: base.yaml\naxes: {rho_t: [0.6], step.alpha: [1.5]}\n",
            "rho_t-0.6_step-alpha-1.5: step.alpha",
        ),
        ("base: base.yaml\naxes: {rho_t: [0.6]}\ncombine: grid\n", "combine"),
        ("base: base.yaml\naxes: {rho_t: [0.6]}\ncluster: {kind: cloud}\n", "cluster.kind"),
        ("base: base.yaml\naxes: {rho_t: [0.6]}\nretries: -1\n", "retries"),
    ],
)
def test_bad_sweep_names_the_field(tmp_path, sweep, field):
    with pytest.raises(ParameterError) as info:
        load_sweep(_files(tmp_path, sweep))
    assert info.value.field == field


def test_validate_checks_a_sweep_file(tmp_path, capsys):
    from openmm_rings.cli import main

    good = _files(tmp_path, "base: base.yaml\naxes: {rho_t: [0.55, 0.6], seed: [1, 2]}\n")
    assert main(["validate", str(good)]) == 0
    out = capsys.readouterr().out
    assert "valid sweep" in out and "4 runs over rho_t, seed" in out
    bad = _files(tmp_path, "base: base.yaml\naxes: {rho_t: [0.6], step.alpha: [1.5]}\n")
    assert main(["validate", str(bad)]) == 2
    assert "step.alpha" in capsys.readouterr().err
