"""Progress display for long runs: a one-line bar on a terminal, leg summaries in logs."""

import sys
import time


class Progress:
    """Reports steps of a run.

    On a terminal it redraws one line (step, rho, P, |F|, rate, ETA) at most a few
    times a second; elsewhere (a log file, a cluster job) it writes one plain line
    per finished leg, and a plain progress line at most every ``log_interval``
    seconds, so a slow leg still shows it is alive without flooding the log.

    Parameters
    ----------
    total : int
        Expected number of steps.
    upper_bound : bool
        Whether ``total`` is only an upper bound (``until`` blocks may stop at a limit
        cycle long before their ``max_cycles``): the ETA is then shown as "<=".
    stream : file, optional
        Defaults to ``sys.stderr``.
    interval : float
        Minimum seconds between redraws on a terminal.
    log_interval : float
        Minimum seconds between progress lines when not on a terminal.
    """

    def __init__(self, total, stream=None, interval=0.2, log_interval=60.0, upper_bound=False):
        self.total = max(int(total), 1)
        self.upper_bound = bool(upper_bound)
        self.stream = stream if stream is not None else sys.stderr
        self.interactive = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.interval = interval
        self.log_interval = log_interval
        self._start = time.monotonic()
        self._first_step = None
        self._last_draw = 0.0

    def update(self, row):
        """Show the state after one step (a row of observables)."""
        if self._first_step is None:
            self._first_step = (row["step"], time.monotonic())
        now = time.monotonic()
        if not self.interactive:
            if self._last_draw == 0.0:
                self._last_draw = now
            elif now - self._last_draw >= self.log_interval:
                self._last_draw = now
                self.stream.write(self._line(row, now) + "\n")
                self.stream.flush()
            return
        if now - self._last_draw < self.interval:
            return
        self._last_draw = now
        self.stream.write("\r" + self._line(row, now) + "\x1b[K")
        self.stream.flush()

    def leg_done(self, row):
        """Mark the end of a leg (a turning point)."""
        text = self._line(row, time.monotonic())
        if self.interactive:
            self.stream.write("\r" + text + "\x1b[K\n")
        else:
            self.stream.write(f"leg {row['leg']} done: {text}\n")
        self.stream.flush()

    def close(self):
        """End the display."""
        if self.interactive:
            self.stream.write("\n")
            self.stream.flush()

    def _line(self, row, now):
        step0, t0 = self._first_step if self._first_step else (row["step"], now)
        done = row["step"] - step0
        rate = done / (now - t0) if now > t0 and done > 0 else 0.0
        left = self.total - row["step"]
        eta = _clock(left / rate) if rate > 0 else "--:--"
        eta = f"<= {eta}" if self.upper_bound and rate > 0 else eta
        speed = f"{rate:.2f} steps/s" if rate >= 1.0 or rate == 0 else f"{1.0 / rate:.0f} s/step"
        width = 20
        filled = int(width * min(row["step"] / self.total, 1.0))
        flag = "" if row["converged"] else " NOT CONVERGED"
        return (
            f"[{'#' * filled}{'.' * (width - filled)}] step {row['step']}/{self.total} "
            f"cycle {row['cycle']} rho {row['rho']:.5f} P {row['P']:.3e} "
            f"|F| {row['fnorm']:.1e}{flag} {speed} ETA {eta}"
        )


def _clock(seconds):
    seconds = int(seconds)
    hours, rest = divmod(seconds, 3600)
    return (
        f"{hours}:{rest // 60:02d}:{rest % 60:02d}"
        if hours
        else f"{rest // 60:02d}:{rest % 60:02d}"
    )
