"""The protocols shipped in protocols/ resolve, and the paper's keep the paper's criterion."""

from pathlib import Path

import pytest
import yaml

from openmm_rings.protocol import load_protocol
from openmm_rings.sweep import load_sweep

PROTOCOLS = Path(__file__).resolve().parents[2] / "protocols"
FILES = [path for pattern in ("*.yaml", "reduced/*.yaml", "100rings/*.yaml")
         for path in sorted(PROTOCOLS.glob(pattern))]
PAPER = [path for path in FILES if path.name.startswith("fig")]


def test_every_figure_has_a_full_and_a_reduced_protocol():
    full = {p.stem for p in PAPER if p.parent == PROTOCOLS}
    reduced = {p.stem for p in PAPER if p.parent.name == "reduced"}
    assert full <= reduced and len(full) == 11
    # Reduced-only variants (other training lengths) are named after their full protocol.
    for stem in reduced - full:
        assert any(stem.startswith(f"{name}_") for name in full), stem


@pytest.mark.parametrize("path", FILES, ids=lambda p: str(p.relative_to(PROTOCOLS)))
def test_shipped_protocols_resolve(path):
    if "axes" in yaml.safe_load(path.read_text()):
        assert load_sweep(path).runs
    else:
        assert load_protocol(path)["name"]


@pytest.mark.parametrize("path", PAPER, ids=lambda p: str(p.relative_to(PROTOCOLS)))
def test_paper_protocols_minimize_to_the_papers_criterion(path):
    # |F| < 1e-7 (SPEC section 3); FIRE's budget, then CG's, before a step is flagged.
    step = load_protocol(path)["step"]
    assert step["ftol"] == 1e-7
    assert step["minimizer"]["method"] == "fire"
    assert step["minimizer"]["fallback"] == "cg"
    assert step["minimizer"]["max_iterations"] >= 400_000


def test_the_readme_shows_the_shipped_quickstart():
    readme = (PROTOCOLS.parent / "README.md").read_text()
    block = readme.split("\n```yaml\nname: quickstart\n", 1)[1].split("\n```", 1)[0]
    shown = yaml.safe_load("name: quickstart\n" + block)
    assert shown == yaml.safe_load((PROTOCOLS / "quickstart.yaml").read_text())


@pytest.mark.parametrize("path", PAPER, ids=lambda p: str(p.relative_to(PROTOCOLS)))
def test_paper_protocols_scale_the_limit_cycle_tolerance_with_size(path):
    # docs/reproduction.md, "The limit-cycle rule": 2.5e-3 at 100 rings, as 1/sqrt(n), on
    # 4 consecutive cycles wherever more than 4 cycles are allowed.
    for item in load_protocol(path)["schedule"]:
        if "until" in item:
            rule = item["until"]
            assert rule["tolerance"] == 2.5e-3 and rule["reference_rings"] == 100
            assert rule["consecutive"] == (4 if rule["max_cycles"] > 4 else 1)
