"""Figure panels tell the truth about short runs (issue 19): no duplicate rod panels, no
self-comparison, unjammed stress distributions that do not flatten the jammed ones,
notes.txt only with notes, N_def explained where it is plotted."""

from types import SimpleNamespace

import numpy as np
import pytest
from matplotlib.figure import Figure

from openmm_rings.results import RunAnalysis, analyze
from openmm_rings.results.figures import figure_cycles
from openmm_rings.results.panels import (
    plot_defect_series,
    plot_orientation_series,
    plot_stress_histograms,
)

COS_LABEL = r"$\langle\cos\Delta\theta\rangle$"


@pytest.fixture(scope="module")
def analysis(cyclic_run):
    """The 4-cycle synthetic run: 4 visits of rho_t, fewer than fig2's 10 and 50."""
    return RunAnalysis(cyclic_run, grid=120)


@pytest.fixture(scope="module")
def fig2(analysis):
    return figure_cycles(analysis)


def texts(ax):
    """Every string an axes shows: title, free text, legend title and entries."""
    out = [ax.get_title()] + [t.get_text() for t in ax.texts]
    legend = ax.get_legend()
    if legend is not None:
        out += [legend.get_title().get_text()] + [t.get_text() for t in legend.get_texts()]
    return out


def rod_axes(fig):
    return [ax for ax in fig.axes if ax.get_title().startswith("rods")]


def test_rod_panels_of_a_short_run_are_not_duplicates(fig2, analysis):
    visits = analysis.run.turning_frames(1).size
    assert visits == 4
    rods = rod_axes(fig2)
    assert len(rods) == 1  # panel h; the old figure drew h and i alike
    assert "all 4 visits (< 10)" in rods[0].get_title()
    assert not any("last 4" in t for ax in fig2.axes for t in texts(ax))
    told = [t for ax in fig2.axes for t in texts(ax) if "last 50 visits" in t]
    assert len(told) == 1 and "the run has only 4" in told[0]


def test_rod_windows_within_the_run_are_both_drawn(analysis):
    fig = figure_cycles(analysis, windows=(2, 3))
    titles = [ax.get_title() for ax in rod_axes(fig)]
    assert len(titles) == 2
    assert "last 2 visits" in titles[0] and "last 3 visits" in titles[1]


def test_orientation_never_compares_the_last_visit_with_itself(analysis):
    rows = analysis.strobe_group(1)
    assert [r["cycle_b"] for r in rows] == [2, 3, 4]
    ax = Figure().subplots()
    plot_orientation_series(ax, analysis)
    lines = {line.get_label(): line for line in ax.get_lines()}
    to_last = lines["to the last visit"]
    assert list(to_last.get_xdata()) == [2, 3]  # not cycle 4: the last visit itself
    assert list(lines["to the previous visit"].get_xdata()) == [2, 3, 4]


def test_two_visits_say_what_the_comparison_to_the_last_needs(tmp_path, synthetic):
    run = synthetic.write_run(tmp_path / "two", n_cycles=2)
    ax = Figure().subplots()
    plot_orientation_series(ax, RunAnalysis(run, grid=120))
    labels = {line.get_label(): len(line.get_xdata()) for line in ax.get_lines()}
    assert labels == {"to the last visit: needs >= 3 visits": 0, "to the previous visit": 1}


def stress_stub(rows, samples):
    return SimpleNamespace(stress=(rows, samples), p_j=1e-6)


def stress_row(delta_rho, pressure, spread):
    return {
        "delta_rho": delta_rho,
        "P_compression": pressure,
        "P_decompression": 0.9 * pressure,
        "median_dP_m": 0.0,
        "std_dP_m": spread,
        "precise": True,
    }


def test_unjammed_stress_does_not_flatten_the_jammed_histogram():
    rng = np.random.default_rng(1)
    rows = [stress_row(0.011, 0.1, 0.02), stress_row(0.04, 4e-10, 1e-9)]
    samples = {"dP_m_0": rng.normal(0.0, 0.02, 512), "dP_m_1": rng.normal(0.0, 1e-9, 512)}
    ax = Figure().subplots()
    plot_stress_histograms(ax, stress_stub(rows, samples))
    assert len(ax.patches) == 1  # one step histogram: the jammed one
    assert ax.get_ylim()[1] < 1e4  # the old spike reached 1e8
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert len(legend) == 2 and "unjammed" in legend[1] and "unjammed" not in legend[0]


def test_zero_spread_is_not_histogrammed_and_all_unjammed_says_so():
    rows = [stress_row(0.01, 0.1, 0.0), stress_row(0.04, 0.0, 0.0)]
    samples = {"dP_m_0": np.zeros(64), "dP_m_1": np.zeros(64)}
    ax = Figure().subplots()
    plot_stress_histograms(ax, stress_stub(rows, samples))
    assert len(ax.patches) == 0
    assert ax.get_yscale() == "linear"
    assert "every density unjammed" in ax.get_title()


def test_n_def_is_explained_where_it_is_plotted(fig2, analysis):
    ax = Figure().subplots()
    assert plot_defect_series(ax, [analysis]) is not None
    assert "6-z" in ax.get_ylabel()
    assert "defect content" in ax.get_legend().get_title().get_text()
    maps = [ax for ax in fig2.axes if r"N_\mathrm{def}=" in ax.get_title()]
    assert len(maps) == 2  # panels d and e
    for ax in maps:
        assert "defect content" in ax.get_legend().get_title().get_text()


def test_no_notes_no_notes_file(cyclic_run, tmp_path):
    (tmp_path / "notes.txt").write_text("an earlier analysis's note\n")
    written, notes = analyze(cyclic_run, out=tmp_path, grid=120, figures=False)
    assert notes == []
    assert "notes.txt" not in {path.name for path in written}
    assert not (tmp_path / "notes.txt").exists()
