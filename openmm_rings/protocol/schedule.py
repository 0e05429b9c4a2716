"""Walking a protocol's schedule: legs, repeated blocks, limit cycles, the density grid.

Box lengths of interior steps lie on the grid L_j = L_0 alpha^j (integer j, L_0 the
quenched initial box), computed afresh from j each time, so decompression revisits
the compression densities bit for bit (alpha_2 = 1 / alpha_1 exactly). Every leg
ends exactly on its target density: its last step is clipped (smaller than alpha).
Probe and frame densities are snapped to the nearest grid point.

The :class:`Cursor` is the whole position in the schedule as plain data, so that a
checkpoint can store it and a resumed run continue from it.

:meth:`Schedule.steps` is the one loop over the steps of a schedule: the runner walks
it to take the steps, and a fork walks it along the source's rows to find where the
two schedules part, so both see the same lengths, leg ends, labels and restarts.
"""

import math
from dataclasses import asdict, dataclass, field

SNAP = 1e-6
"""Grid distances below this fraction of a step count as on the grid point."""


@dataclass(frozen=True)
class DensityGrid:
    """The density lattice of a run.

    Parameters
    ----------
    n_monomers : int
    box_length : float
        L_0, the box side at j = 0.
    alpha : float
        Compression factor per step, in (0, 1).
    """

    n_monomers: int
    box_length: float
    alpha: float

    def length(self, j):
        """Box side of grid point ``j`` (int)."""
        return self.box_length * self.alpha**j

    def index(self, box_length):
        """Real-valued grid coordinate of a box side."""
        return math.log(box_length / self.box_length) / math.log(self.alpha)

    def length_at_density(self, rho):
        """Box side at monomer density ``rho``."""
        return math.sqrt(self.n_monomers / rho)

    def nearest_index(self, rho):
        """Grid point nearest a density."""
        return round(self.index(self.length_at_density(rho)))

    def next_length(self, box_length, target_length):
        """The next step's box side from ``box_length`` towards ``target_length``.

        Returns
        -------
        length : float
            The next grid point, or exactly ``target_length`` when the next grid
            point would reach or pass it.
        ends_leg : bool
            Whether this step lands on the target.
        """
        j, j_target = self.index(box_length), self.index(target_length)
        if j_target > j:
            j_next = math.floor(j + SNAP) + 1
            if j_next >= j_target - SNAP:
                return target_length, True
        else:
            j_next = math.ceil(j - SNAP) - 1
            if j_next <= j_target + SNAP:
                return target_length, True
        return self.length(j_next), False

    def grid_index(self, box_length):
        """Integer grid point of a box side, or None when it is off the grid."""
        j = self.index(box_length)
        return round(j) if abs(j - round(j)) < SNAP else None


@dataclass
class Cursor:
    """Position in a schedule (plain data, JSON-serialisable).

    Attributes
    ----------
    item : int
        Index of the schedule item (leg or block) being walked.
    repetition : int
        Repetition of the current block, from 0.
    leg : int
        Leg within the current item.
    step : int
        Quasistatic steps done so far (0 is the initial state).
    cycle : int
        Cycle counter: the number of compression legs begun so far, so a cycle is
        one compression and the decompression after it, whatever the blocks.
    legs_done : int
        Legs completed so far.
    box_length : float
        Current box side.
    probes : dict
        For ``until`` blocks: pressure at each probe grid point, per repetition and
        leg, ``{"rep": {"leg:j": P}}``.
    converged_cycles : dict
        For each ``until`` block (by item index) the repetition at which the limit
        cycle was reached, or -1 when ``max_cycles`` ran out first.
    done : bool
    """

    item: int = 0
    repetition: int = 0
    leg: int = 0
    step: int = 0
    cycle: int = 0
    legs_done: int = 0
    steps_in_leg: int = 0
    box_length: float = 0.0
    probes: dict = field(default_factory=dict)
    converged_cycles: dict = field(default_factory=dict)
    done: bool = False

    def as_dict(self):
        """The cursor as plain data."""
        return asdict(self)


def probe_changes(probes):
    """Largest change of P at the probes into each repetition from the one before.

    Parameters
    ----------
    probes : dict
        :attr:`Cursor.probes`: ``{"rep": {"leg:j": P}}``.

    Returns
    -------
    dict of int to float
        Repetition -> max |P_rep - P_(rep-1)| over the probes (reduced pressure), for
        the repetitions whose probes and the previous repetition's are all known and the
        same set (not the first, nor one still being walked).
    """
    changes = {}
    for rep, now in probes.items():
        before = probes.get(str(int(rep) - 1))
        if before is not None and now and set(now) == set(before):
            changes[int(rep)] = max(abs(now[k] - before[k]) for k in now)
    return dict(sorted(changes.items()))


def _quiet_cycles(changes, tolerance, last):
    """Repetitions in a row, ending with ``last``, whose probe change is below ``tolerance``.

    ``changes`` is :func:`probe_changes`'s; a repetition without a change ends the run.
    """
    quiet = 0
    while changes.get(last - quiet, math.inf) < tolerance:
        quiet += 1
    return quiet


@dataclass(frozen=True)
class LimitCycleProgress:
    """Where an ``until`` block stands (:meth:`Schedule.limit_cycle_progress`).

    Attributes
    ----------
    block : int
        Index of the block in the schedule.
    changes : dict of int to float
        Completed cycle of the block (from 1) -> largest change of P at the probes
        into it from the cycle before (reduced pressure).
    tolerance : float
        The tolerance the rule applies to this assembly (:meth:`Schedule.tolerance`).
    quiet : int
        Cycles in a row, ending with the last completed one, whose change is below it.
    consecutive : int
        Cycles in a row the rule asks for.
    """

    block: int
    changes: dict
    tolerance: float
    quiet: int
    consecutive: int


@dataclass
class ScheduledStep:
    """One step of a schedule, as :meth:`Schedule.steps` yields it.

    Attributes
    ----------
    number : int
        The step's number (``cursor.step`` once it is recorded).
    box_length : float
        The box side the step goes to.
    ends_leg : bool
        Whether the step lands on its leg's target.
    direction : int
        +1 compression, -1 decompression.
    leg : int
        Legs completed before this step (the ``leg`` column).
    cycle : int
        The cycle counter of the step (the ``cycle`` column).
    restarts : bool
        Set by :meth:`record`: the minimizer restarts after this step (a leg end, a
        multiple of ``checkpoint_every``, or the end of the schedule), so a
        checkpoint taken here carries no minimizer state.
    """

    number: int
    box_length: float
    ends_leg: bool
    direction: int
    leg: int
    cycle: int
    restarts: bool = False
    recorded: bool = field(default=False, repr=False)
    _advance: object = field(default=None, repr=False, compare=False)

    def record(self, pressure):
        """Advance the cursor past this step, with the pressure it ended at.

        Returns
        -------
        bool
            :attr:`restarts`.
        """
        self.restarts = self._advance(self, pressure)
        self.recorded = True
        return self.restarts


class Schedule:
    """A resolved schedule walked over a density grid.

    Parameters
    ----------
    items : list of dict
        The resolved ``schedule`` section (legs ``{"to": rho}`` and blocks).
    grid : DensityGrid or None
        None for a schedule that is only asked about its limit-cycle rule
        (:meth:`tolerance`, :meth:`limit_cycle_progress`), not walked.
    n_rings : int, optional
        Rings in the assembly: an ``until`` tolerance stated for ``reference_rings``
        rings is scaled to it (:meth:`tolerance`).
    """

    def __init__(self, items, grid, n_rings=None):
        self.items = items
        self.grid = grid
        self.n_rings = n_rings

    def tolerance(self, rule):
        """The pressure tolerance an ``until`` rule applies to this assembly.

        Pressure at a probe density moves from cycle to cycle by the sum of the
        rearrangements a cycle holds. Their number grows as the number of rings n and
        each moves P by ~1/n, so the change falls as 1/sqrt(n): a tolerance stated for
        ``reference_rings`` rings applies as ``tolerance * sqrt(reference_rings / n)``
        for n >= ``reference_rings``. It is not loosened for smaller n: there the change
        is collective, not a sum of local events, and a looser tolerance stopped a
        25-ring run while its network still rearranged (docs/reproduction.md, "The
        limit-cycle rule"). Without ``reference_rings`` (or without n) it applies as given.

        Parameters
        ----------
        rule : dict
            A resolved ``until`` mapping.

        Returns
        -------
        float
            Reduced pressure.
        """
        reference = rule.get("reference_rings")
        if reference is None or self.n_rings is None:
            return rule["tolerance"]
        return rule["tolerance"] * math.sqrt(reference / max(self.n_rings, reference))

    def start(self):
        """A cursor at the beginning, at the grid origin."""
        return Cursor(box_length=self.grid.box_length)

    def legs_of(self, item):
        """Leg targets of a schedule item."""
        return item["legs"] if "legs" in item else [item]

    def target(self, cursor):
        """Target density of the current leg."""
        return self.legs_of(self.items[cursor.item])[cursor.leg]["to"]

    def direction(self, cursor):
        """+1 for a compression leg, -1 for decompression."""
        target = self.grid.length_at_density(self.target(cursor))
        return 1 if target < cursor.box_length else -1

    def next_length(self, cursor):
        """Box side of the next step and whether it ends the current leg."""
        return self.grid.next_length(
            cursor.box_length, self.grid.length_at_density(self.target(cursor))
        )

    def begin_step(self, cursor):
        """Count a new cycle when a compression leg takes its first step."""
        if cursor.steps_in_leg == 0 and self.direction(cursor) == 1:
            cursor.cycle += 1

    def record_step(self, cursor, box_length, pressure):
        """Advance the cursor by one step; remember P at probe grid points."""
        cursor.step += 1
        cursor.steps_in_leg += 1
        cursor.box_length = box_length
        item = self.items[cursor.item]
        if "until" in item:
            j = self.grid.grid_index(box_length)
            if j in {self.grid.nearest_index(p) for p in item["until"]["probes"]}:
                rep = cursor.probes.setdefault(str(cursor.repetition), {})
                rep[f"{cursor.leg}:{j}"] = pressure

    def finish_leg(self, cursor):
        """Move past the current leg; decide block repetitions and limit cycles."""
        cursor.legs_done += 1
        cursor.steps_in_leg = 0
        item = self.items[cursor.item]
        cursor.leg += 1
        if cursor.leg < len(self.legs_of(item)):
            return
        cursor.leg = 0
        if "repeat" in item and cursor.repetition + 1 < item["repeat"]:
            cursor.repetition += 1
            return
        if "until" in item and not self._limit_cycle_reached(cursor, item):
            cursor.repetition += 1
            return
        cursor.item += 1
        cursor.repetition = 0
        cursor.probes = {}
        cursor.done = cursor.item == len(self.items)

    def steps(self, cursor, checkpoint_every):
        """Yield the remaining steps of the schedule from ``cursor``.

        The walker takes each :class:`ScheduledStep` and calls its
        :meth:`~ScheduledStep.record` with the pressure reached before asking for the
        next one; that moves ``cursor`` on (the step, the leg end, the limit-cycle
        probes). A walker may stop early (a fork where the schedules part).

        Parameters
        ----------
        cursor : Cursor
            Changed in place.
        checkpoint_every : int
            ``output.checkpoint_every``: the minimizer restarts at its multiples.

        Raises
        ------
        RuntimeError
            When asked for a step before the previous one was recorded.
        """

        def advance(step, pressure):
            self.record_step(cursor, step.box_length, pressure)
            if step.ends_leg:
                self.finish_leg(cursor)
            return step.ends_leg or cursor.step % checkpoint_every == 0 or cursor.done

        while not cursor.done:
            self.begin_step(cursor)
            box_length, ends_leg = self.next_length(cursor)
            step = ScheduledStep(
                cursor.step + 1,
                box_length,
                ends_leg,
                self.direction(cursor),
                cursor.legs_done,
                cursor.cycle,
                _advance=advance,
            )
            yield step
            if not step.recorded:
                raise RuntimeError(f"step {step.number} was not recorded before the next")

    def _limit_cycle_reached(self, cursor, item):
        rule = item["until"]
        tolerance = self.tolerance(rule)
        quiet = _quiet_cycles(probe_changes(cursor.probes), tolerance, cursor.repetition)
        if quiet >= rule.get("consecutive", 1):
            cursor.converged_cycles[str(cursor.item)] = cursor.repetition + 1
            return True
        if cursor.repetition + 1 >= rule["max_cycles"]:
            cursor.converged_cycles[str(cursor.item)] = -1
            return True
        return False

    def limit_cycle_progress(self, cursor):
        """How far the ``until`` block being walked is from its limit cycle.

        Parameters
        ----------
        cursor : Cursor

        Returns
        -------
        LimitCycleProgress or None
            None when the cursor is not inside an ``until`` block.
        """
        item = {} if cursor.done or cursor.item >= len(self.items) else self.items[cursor.item]
        if "until" not in item:
            return None
        rule = item["until"]
        tolerance = self.tolerance(rule)
        changes = probe_changes(cursor.probes)
        # Repetitions before the current one are complete: the quiet ones that end the
        # record are what the rule counts when the current one finishes.
        return LimitCycleProgress(
            block=cursor.item,
            changes={r + 1: c for r, c in changes.items() if r < cursor.repetition},
            tolerance=tolerance,
            quiet=_quiet_cycles(changes, tolerance, cursor.repetition - 1),
            consecutive=rule.get("consecutive", 1),
        )

    def leg_plan(self, box_length):
        """Every leg as walked from a starting box (``until`` blocks at ``max_cycles``).

        Parameters
        ----------
        box_length : float
            Starting box side (reduced).

        Returns
        -------
        list of dict
            One per leg walked, in order: ``item`` (index into the schedule),
            ``repetition``, ``leg`` (index in its block), ``rho_from``, ``rho_to``,
            ``direction`` (+1 compression, -1 decompression) and ``steps``.
        """
        plan, length = [], box_length
        n = self.grid.n_monomers
        for k, item in enumerate(self.items):
            repeats = item.get("repeat") or item.get("until", {}).get("max_cycles", 1)
            for r in range(repeats):
                for j, leg in enumerate(self.legs_of(item)):
                    target = self.grid.length_at_density(leg["to"])
                    start, steps = length, 0
                    while True:
                        length, ends = self.grid.next_length(length, target)
                        steps += 1
                        if ends:
                            break
                    plan.append({
                        "item": k, "repetition": r, "leg": j, "rho_from": n / start**2,
                        "rho_to": leg["to"], "direction": 1 if target < start else -1,
                        "steps": steps,
                    })
        return plan

    def count_steps(self, box_length):
        """Steps of the whole schedule from a starting box (until blocks at max_cycles).

        Also checks that no leg has zero length.

        Returns
        -------
        int
            Number of quasistatic steps (an upper bound when an ``until`` block
            converges before ``max_cycles``).

        Raises
        ------
        ValueError
            ``(path, message)`` for a leg whose target equals its starting density.
        """
        steps, length = 0, box_length
        for k, item in enumerate(self.items):
            repeats = item.get("repeat") or item.get("until", {}).get("max_cycles", 1)
            for r in range(repeats):
                for j, leg in enumerate(self.legs_of(item)):
                    target = self.grid.length_at_density(leg["to"])
                    if abs(self.grid.index(target) - self.grid.index(length)) < SNAP:
                        path = f"schedule[{k}]" + (f".legs[{j}]" if "legs" in item else "")
                        if r == 0 or len(self.legs_of(item)) == 1:
                            raise ValueError(
                                path,
                                "target equals the density the leg starts "
                                f"from ({leg['to']}): a leg must move",
                            )
                    while True:
                        length, ends = self.grid.next_length(length, target)
                        steps += 1
                        if ends:
                            break
        return steps
