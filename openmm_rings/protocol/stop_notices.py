"""Stop notices: ``status.json`` says failed the moment SIGTERM or SIGINT arrives."""

import contextlib
import signal
import socket
import threading


@contextlib.contextmanager
def stop_notices(run):
    """Write status.json = failed the moment SIGTERM or SIGINT arrives.

    Python runs a signal's handler only between bytecodes of the main thread, so not
    while it is inside one long OpenMM call, which releases the GIL. The C-level
    handler still writes the signal number to the wakeup socket at once; a thread
    waiting on it records the stop (:meth:`Run.record_stop`) before a scheduler's
    SIGKILL can follow, and the main thread's KeyboardInterrupt then ends the run.
    """
    reader, writer = socket.socketpair()
    writer.setblocking(False)
    previous = signal.set_wakeup_fd(writer.fileno(), warn_on_full_buffer=False)

    def watch():
        while True:
            try:
                data = reader.recv(16)
            except OSError:
                return
            if not data:
                return
            names = [signal.Signals(b).name for b in data if b in _STOP_SIGNALS]
            if names:
                run.record_stop(f"interrupted by {names[0]}")

    watcher = threading.Thread(target=watch, name="stop-notices", daemon=True)
    watcher.start()
    try:
        yield
    finally:
        signal.set_wakeup_fd(previous)
        writer.close()
        reader.shutdown(socket.SHUT_RDWR)
        watcher.join(timeout=5)
        reader.close()


_STOP_SIGNALS = {signal.SIGTERM, signal.SIGINT}
