"""Platform helpers: OpenMM's repeated pocl warning is dropped, other output kept."""

import os

import pytest

from openmm_rings import platform
from openmm_rings.platform import POCL_WARNING, available_platforms, create_context


def write_fd1(text):
    """Write below Python, as OpenMM's std::cout does."""
    os.write(1, text.encode())


def test_the_warning_passes_once_and_other_output_stays(capfd, monkeypatch):
    monkeypatch.setattr(platform, "_warned", False)
    for k in range(3):
        with platform.openmm_quietly():
            write_fd1(f"{POCL_WARNING}  Results may be incorrect.\n")
            write_fd1(f"line {k}\n")
    out = capfd.readouterr().out
    assert out.count(POCL_WARNING) == 1
    assert [line for line in out.splitlines() if line.startswith("line")] == [
        "line 0", "line 1", "line 2"]


def test_output_is_restored_after_an_error(capfd, monkeypatch):
    monkeypatch.setattr(platform, "_warned", True)
    with pytest.raises(RuntimeError), platform.openmm_quietly():
        write_fd1(f"{POCL_WARNING}\nkept\n")
        raise RuntimeError("inside")
    write_fd1("after\n")
    assert capfd.readouterr().out == "kept\nafter\n"


@pytest.mark.skipif("OpenCL" not in available_platforms(), reason="no OpenCL platform")
def test_contexts_on_opencl_warn_at_most_once(capfd, monkeypatch):
    import openmm

    monkeypatch.setattr(platform, "_warned", False)
    system = openmm.System()
    system.addParticle(1.0)
    for _ in range(3):
        context = create_context(system, platform="OpenCL")
        del context
    assert capfd.readouterr().out.count(POCL_WARNING) <= 1
