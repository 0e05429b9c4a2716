"""Exceptions raised by openmm-rings."""


class ParameterError(ValueError):
    """A user-supplied parameter is outside its allowed range.

    Parameters
    ----------
    field : str
        Name of the offending parameter, as the user spelled it (``"n_rings"``,
        ``"step.alpha"``).
    message : str
        What is wrong and what is allowed.

    Attributes
    ----------
    field, message : str
        As given; ``str(err)`` is ``"field: message"``.
    """

    def __init__(self, field, message):
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}")


class BondBrokenError(RuntimeError):
    """A FENE bond reached its maximum extension R_F, where the potential diverges.

    Parameters
    ----------
    bonds : ndarray, shape (M, 2)
        Monomer indices of the broken bonds.
    lengths : ndarray, shape (M,)
        Their lengths (reduced units).
    r_max : float
        The maximum extension R_F.
    """

    def __init__(self, bonds, lengths, r_max):
        self.bonds = bonds
        self.lengths = lengths
        shown = ", ".join(
            f"{i}-{j} (r = {r:.4f})"
            for (i, j), r in list(zip(bonds.tolist(), lengths, strict=False))[:5]
        )
        more = f" and {len(bonds) - 5} more" if len(bonds) > 5 else ""
        super().__init__(
            f"{len(bonds)} FENE bond(s) at or beyond R_F = {r_max}: {shown}{more}. "
            "The configuration is unphysical (overlapping or overstretched rings); "
            "use a smaller compression step or a lower starting density."
        )


def interruption(err):
    """The KeyboardInterrupt that ``err`` is, or was raised from (None if neither).

    A C extension such as OpenMM's SWIG wrapper turns a KeyboardInterrupt raised inside
    it (by a signal handler) into a SystemError whose cause is the interrupt; that is
    still the stop the user asked for.

    Parameters
    ----------
    err : BaseException

    Returns
    -------
    KeyboardInterrupt or None
        ``err`` itself, or the first KeyboardInterrupt reached by following each
        exception's ``__cause__``, else its ``__context__`` unless that was suppressed
        (``raise ... from None``).
    """
    seen = set()
    while err is not None and id(err) not in seen:
        if isinstance(err, KeyboardInterrupt):
            return err
        seen.add(id(err))
        if err.__cause__ is not None:
            err = err.__cause__
        else:
            err = None if err.__suppress_context__ else err.__context__
    return None
