"""What the figure modules share: resolution, panel letters, saving."""

from pathlib import Path

from ..plots import panel_label

DPI = 150
LETTERS = "abcdefghijklmnopqrstuvwxyz"


def label_all(axes):
    """Letter the panels a, b, c, ... in order."""
    for letter, ax in zip(LETTERS, axes, strict=False):
        panel_label(ax, letter)


def save(fig, path):
    """Save a figure as PNG and return the path."""
    path = Path(path)
    fig.savefig(path, dpi=fig.dpi)
    return path
