"""Values and checks of the ``analyze`` and ``render`` options, without heavy imports.

:mod:`.commands` builds its parsers from these, so that ``openmm-rings --help`` does
not load matplotlib or the analysis stack.
"""

import numpy as np

from openmm_rings.errors import ParameterError

MAX_SERIES_FRAMES = 2000
"""Default limit on the frames of the frame-by-frame series (``--max-frames``)."""
COLORINGS = ("asphericity", "coordination")
FRAME_SPEC_HELP = (
    "frames to draw: comma-separated frame positions (0, 5, -1 counts from the end), "
    "'all', 'turning' (last step of every leg) or 'every:K'"
)


def check_densities(densities):
    """Validate ``--density`` values (positive, finite); None for an empty list."""
    if not densities:
        return None
    values = [float(rho) for rho in densities]
    bad = [rho for rho in values if not (np.isfinite(rho) and rho > 0)]
    if bad:
        raise ParameterError("--density", f"densities must be positive numbers, got {bad}")
    return values


def check_grid(grid):
    """Validate ``--grid`` (an integer >= 2, or None for the default)."""
    if grid is None:
        return None
    if int(grid) != grid or grid < 2:
        raise ParameterError("--grid", f"must be an integer >= 2, got {grid!r}")
    return int(grid)
