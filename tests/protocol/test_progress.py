"""Progress display: a redrawn bar on a terminal, sparse plain lines in logs."""

import io

from openmm_rings.protocol import progress as progress_module
from openmm_rings.protocol.progress import Progress


def _row(step):
    return {"step": step, "leg": 0, "cycle": 1, "rho": 0.1, "P": 1e-3, "fnorm": 9e-8,
            "converged": True}


class _Clock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


def test_log_gets_a_line_per_interval_and_per_leg(monkeypatch):
    clock = _Clock()
    monkeypatch.setattr(progress_module.time, "monotonic", clock)
    stream = io.StringIO()
    bar = Progress(10, stream=stream, log_interval=60.0)
    assert not bar.interactive
    for step in range(1, 8):
        clock.now += 25.0  # one step every 25 s: a line at most every 60 s
        bar.update(_row(step))
    lines = stream.getvalue().splitlines()
    assert len(lines) == 2
    assert all("\r" not in line and "\x1b" not in line for line in lines)
    assert "step 4/10" in lines[0] and "step 7/10" in lines[1] and "ETA" in lines[0]
    bar.leg_done(_row(7))
    assert stream.getvalue().splitlines()[-1].startswith("leg 0 done: ")


def test_terminal_redraws_one_line(monkeypatch):
    clock = _Clock()
    monkeypatch.setattr(progress_module.time, "monotonic", clock)

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    stream = Terminal()
    bar = Progress(10, stream=stream, interval=0.2)
    for step in range(1, 4):
        clock.now += 1.0
        bar.update(_row(step))
    text = stream.getvalue()
    assert text.count("\r") == 3 and "\n" not in text
    assert "step 3/10" in text.split("\r")[-1]


def test_slow_steps_show_seconds_per_step_and_a_bounded_eta(monkeypatch):
    """A 100-ring step takes minutes: the rate reads 's/step', and under an ``until``
    block (total steps an upper bound) the ETA is marked '<='."""
    clock = _Clock()
    monkeypatch.setattr(progress_module.time, "monotonic", clock)
    stream = io.StringIO()
    bar = Progress(100, stream=stream, log_interval=60.0, upper_bound=True)
    for step in range(1, 4):
        clock.now += 250.0
        bar.update(_row(step))
    line = stream.getvalue().splitlines()[-1]
    # steps 1 -> 3 in 500 s: 250 s/step, 97 steps left: <= 6:44:10
    assert "250 s/step" in line and "ETA <= 6:44:10" in line
    fast = Progress(10, stream=io.StringIO(), log_interval=0.0)
    fast.update(_row(1))
    clock.now += 0.5
    fast.update(_row(2))
    assert "2.00 steps/s ETA 00:04" in fast.stream.getvalue()
