"""status.json tells the truth after every kind of stop, at every stage of a run."""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from openmm_rings.cli import main
from openmm_rings.errors import interruption
from openmm_rings.io import read_observables


def _status(directory):
    return json.loads((directory / "status.json").read_text())


def _command(protocol, out):
    return [sys.executable, "-m", "openmm_rings.cli", "run", str(protocol), "--out", str(out)]


def test_sigterm_during_equilibration_says_failed_and_resume_finishes(
    tiny_protocol, tmp_path, capsys
):
    slow = tmp_path / "slow_start.yaml"
    slow.write_text(
        tiny_protocol.read_text()
        .replace("equilibration_time: 1.0", "equilibration_time: 60.0")
        .replace("  - repeat: 2\n    legs: [{to: 0.5}, {to: 0.6}]\n", "")
    )
    out = tmp_path / "run"
    process = subprocess.Popen(_command(slow, out), stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while not (out / "topology.psf").exists() and time.monotonic() < deadline:
        time.sleep(0.01)
    os.kill(process.pid, signal.SIGTERM)
    _, stderr = process.communicate()
    assert process.returncode == 130, stderr
    assert not (out / "observables.csv").exists()  # it was stopped while equilibrating
    status = _status(out)
    assert status["status"] == "failed" and status["error"] == "interrupted by SIGTERM"
    assert status["steps"] == 0
    assert main(["status", str(out)]) == 0
    assert (
        f"{out}: failed before step 0 (interrupted by SIGTERM); resume: openmm-rings run "
        f"{out}/protocol.yaml --out {out} --resume"
    ) in capsys.readouterr().out
    assert subprocess.run(_command(slow, out) + ["--resume"], capture_output=True).returncode == 0
    assert _status(out)["status"] == "done"


def test_an_exception_mid_run_says_failed_with_its_reason(tiny_protocol, tmp_path, monkeypatch):
    import openmm_rings.protocol.runner as runner

    step = runner.quasistatic_step
    calls = []

    def failing(*args, **kwargs):
        calls.append(1)
        if len(calls) == 10:
            raise RuntimeError("the device went away")
        return step(*args, **kwargs)

    out = tmp_path / "run"
    with monkeypatch.context() as patch:
        patch.setattr(runner, "quasistatic_step", failing)
        with pytest.raises(RuntimeError, match="device went away"):
            main(["run", str(tiny_protocol), "--out", str(out)])
    status = _status(out)
    assert status["status"] == "failed"
    assert status["error"] == "RuntimeError: the device went away"
    assert status["steps"] == 9

    seen = []

    def watching(*args, **kwargs):
        if not seen:
            seen.append(_status(out)["status"])
        return step(*args, **kwargs)

    # A resumed run says "running" from its start, not the failure it resumes.
    with monkeypatch.context() as patch:
        patch.setattr(runner, "quasistatic_step", watching)
        assert main(["run", str(tiny_protocol), "--out", str(out), "--resume"]) == 0
    assert seen == ["running"]
    assert _status(out)["status"] == "done"
    assert read_observables(out / "observables.csv")["step"][-1] == 53


def test_a_sigterm_that_openmm_wraps_in_a_system_error_is_still_a_sigterm(
    tiny_protocol, tmp_path, monkeypatch, capsys
):
    """The CLI's SIGTERM handler raises KeyboardInterrupt wherever the main thread is;
    inside an OpenMM (SWIG) call it comes back as a SystemError caused by it."""
    import openmm_rings.protocol.runner as runner

    step = runner.quasistatic_step
    calls = []

    def wrapped_stop(*args, **kwargs):
        calls.append(1)
        if len(calls) == 5:
            try:
                raise KeyboardInterrupt("SIGTERM")
            except KeyboardInterrupt as stop:
                raise SystemError("<built-in function Vec3> returned a result with an "
                                  "exception set") from stop
        return step(*args, **kwargs)

    out = tmp_path / "run"
    with monkeypatch.context() as patch:
        patch.setattr(runner, "quasistatic_step", wrapped_stop)
        assert main(["run", str(tiny_protocol), "--out", str(out)]) == 130
    assert "openmm-rings: interrupted by SIGTERM; continue" in capsys.readouterr().err
    status = _status(out)
    assert status["status"] == "failed" and status["error"] == "interrupted by SIGTERM"
    assert status["steps"] == 4
    assert main(["run", str(tiny_protocol), "--out", str(out), "--resume"]) == 0
    assert _status(out)["status"] == "done"


def _raised(make):
    try:
        make()
    except BaseException as err:  # noqa: BLE001 - the test inspects what was raised
        return err
    raise AssertionError("nothing raised")


def _chain(outer, inner, link):
    """``outer`` raised while handling ``inner``: from it, from None, or implicitly."""
    def make():
        try:
            raise inner
        except BaseException as caught:
            if link == "from":
                raise outer from caught
            if link == "none":
                raise outer from None
            raise outer  # noqa: B904 - the implicit __context__ is the case tested
    return _raised(make)


def test_the_interrupt_in_an_errors_chain_is_found_unless_suppressed():
    stop = KeyboardInterrupt("SIGINT")
    assert interruption(stop) is stop
    assert interruption(_chain(SystemError("x"), KeyboardInterrupt("SIGTERM"), "from")).args \
        == ("SIGTERM",)
    # an error raised while a stop unwinds (a cleanup that failed) is still that stop
    assert interruption(_chain(OSError("x"), KeyboardInterrupt("SIGTERM"), "implicit")).args \
        == ("SIGTERM",)
    # two levels down: SystemError from RuntimeError from the interrupt
    deep = _chain(SystemError("outer"), _chain(RuntimeError("mid"), KeyboardInterrupt("SIGINT"),
                                               "from"), "from")
    assert interruption(deep).args == ("SIGINT",)
    # 'from None' says the interrupt did not cause it; an unrelated chain has none
    assert interruption(_chain(ValueError("x"), KeyboardInterrupt("SIGINT"), "none")) is None
    assert interruption(_chain(SystemError("x"), ValueError("inner"), "from")) is None


def test_a_failure_before_the_run_begins_writes_no_status(tiny_protocol, tmp_path, monkeypatch):
    import openmm_rings.protocol.runner as runner

    def broken(*args, **kwargs):
        raise RuntimeError("no platform")

    out = tmp_path / "run"
    monkeypatch.setattr(runner, "Minimizer", broken)
    with pytest.raises(RuntimeError):
        main(["run", str(tiny_protocol), "--out", str(out)])
    # Nothing of the run exists, so nothing claims it: a plain rerun may start it.
    assert not (out / "status.json").exists()
    monkeypatch.undo()
    assert main(["run", str(tiny_protocol), "--out", str(out)]) == 0


def test_sigterm_inside_a_long_openmm_call_is_recorded_before_a_sigkill(tiny_protocol, tmp_path):
    """A scheduler's SIGTERM, then SIGKILL after a grace period shorter than one call.

    The first minimization here is one OpenMM call of ~1e5 FIRE iterations (ftol out of
    reach), so Python's own handler cannot run before the SIGKILL; status.json must
    say failed all the same (written by the CLI's wakeup-fd thread).
    """
    long = tmp_path / "long.yaml"
    long.write_text(
        tiny_protocol.read_text().replace(
            "platform: Reference}",
            "platform: Reference, ftol: 1.0e-14, minimizer: {max_iterations: 300000}}",
        )
    )
    out = tmp_path / "run"
    process = subprocess.Popen(_command(long, out), stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while not (out / "topology.psf").exists() and time.monotonic() < deadline:
        time.sleep(0.01)
    time.sleep(4.0)  # past equilibration and the device Context's creation (~1 s, more on
    # a loaded machine): inside the one FIRE call, which lasts > 40 s
    os.kill(process.pid, signal.SIGTERM)
    time.sleep(1.5)  # the grace period
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    assert process.returncode == -signal.SIGKILL  # it was still inside the call
    status = _status(out)
    assert status["status"] == "failed" and status["error"] == "interrupted by SIGTERM"


def test_a_wrapped_interrupt_outside_a_run_still_exits_130(tiny_protocol, tmp_path,
                                                           monkeypatch, capsys):
    """Before a run executes (opening it, building its system), a SIGTERM that an
    extension returned as a SystemError still ends the command as an interruption."""
    from openmm_rings.protocol import Run

    def opening(*args, **kwargs):
        raise _chain(SystemError("wrapped"), KeyboardInterrupt("SIGTERM"), "from")

    monkeypatch.setattr(Run, "open", classmethod(lambda cls, *a, **k: opening()))
    assert main(["run", str(tiny_protocol), "--out", str(tmp_path / "run")]) == 130
    assert "openmm-rings: interrupted by SIGTERM" in capsys.readouterr().err
