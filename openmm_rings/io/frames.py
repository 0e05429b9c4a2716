"""One frame, several trajectory files: the AMBER NetCDF and the GSD viewer file.

The runner (and a fork) writes each kept frame once, to :class:`FrameWriters`, which
passes it to every writer it holds; they share one interface (``write``, ``sync``,
``close``, ``n_frames``), so adding a format is one writer and one line here.
"""

import numpy as np


def checked_frame(positions, box_length, n_atoms):
    """A frame's positions as float64 (n_atoms, 3) and L as float, or ValueError.

    Shared by the trajectory writers (NetCDF and GSD): the shape, finite positions, and
    a finite L > 0.
    """
    positions = np.asarray(positions, dtype=np.float64)
    if positions.shape != (n_atoms, 3):
        raise ValueError(f"positions must have shape ({n_atoms}, 3), got {positions.shape}")
    if not np.all(np.isfinite(positions)):
        raise ValueError("positions contain NaN or infinite values")
    box_length = float(box_length)
    if not (np.isfinite(box_length) and box_length > 0):
        raise ValueError(f"box_length must be finite and > 0, got {box_length}")
    return positions, box_length


class FrameWriters:
    """Writers fed the same frames.

    Parameters
    ----------
    *writers
        Objects with ``write(positions, box_length, time, **scalars)``, ``sync()``,
        ``close()`` and ``n_frames``; the first is the primary (its count is the one
        a checkpoint records).
    """

    def __init__(self, *writers):
        if not writers:
            raise ValueError("FrameWriters needs at least one writer")
        self.writers = writers

    @property
    def n_frames(self):
        """Frames in the primary writer; every writer holds as many."""
        counts = {w.n_frames for w in self.writers}
        if len(counts) != 1:
            raise RuntimeError(f"trajectory writers disagree on the frame count: {counts}")
        return self.writers[0].n_frames

    def write(self, positions, box_length, time, **scalars):
        """Append one frame to every writer."""
        for writer in self.writers:
            writer.write(positions, box_length, time, **scalars)

    def sync(self):
        """Flush and fsync every writer."""
        for writer in self.writers:
            writer.sync()

    def close(self):
        """Close every writer (idempotent)."""
        for writer in self.writers:
            writer.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc_info):
        self.close()
