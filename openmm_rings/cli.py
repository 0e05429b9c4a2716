"""The ``openmm-rings`` command line.

Exit codes: 0 success, 1 runtime failure, 2 bad input (the message names the field),
3 a run that finished with steps that did not reach the force tolerance (flagged in
observables.csv), 130 interrupted (Ctrl-C, or SIGTERM from a batch scheduler at its time
limit): the run directory's ``status.json`` then says ``failed`` with the reason, and
``--resume`` continues from the last checkpoint.
"""

import argparse
import math
import os
import signal
import sys
from pathlib import Path

from openmm_rings.errors import ParameterError, interruption


def _demo(args):
    from openmm_rings import Assembly
    from openmm_rings.platform import select_platform

    assembly = Assembly.generate(
        args.system, n_rings=args.n_rings, mean_monomers=args.mean_monomers, seed=args.seed
    )
    platform_name = select_platform(args.platform, assembly.n_monomers)[0].getName()
    numpy_result = assembly.evaluate()
    openmm_result = assembly.evaluate_openmm(platform_name=platform_name)
    n = assembly.n_monomers
    print(
        f"system {args.system}: {assembly.topology.n_rings} rings, {n} monomers, "
        f"L = {assembly.box_length:.4f}, rho = {assembly.density:.5f} (seed {args.seed})"
    )
    print(f"{'':>22}{'numpy (float64)':>20}{'OpenMM ' + platform_name:>20}")
    for label, attr in (
        ("E / N", "energy"),
        ("E_wca / N", "energy_wca"),
        ("E_fene / N", "energy_fene"),
        ("E_bend / N", "energy_bend"),
    ):
        print(
            f"{label:>22}{getattr(numpy_result, attr) / n:>20.12f}"
            f"{getattr(openmm_result, attr) / n:>20.12f}"
        )
    print(f"{'|F|_2':>22}{numpy_result.fnorm:>20.3e}{openmm_result.fnorm:>20.3e}")
    print(f"{'P':>22}{numpy_result.pressure:>20.3e}")
    return 0


def _validate(args):
    from openmm_rings.protocol import Run, load_protocol
    from openmm_rings.protocol.fork import plan_fork
    from openmm_rings.sweep import load_sweep
    from openmm_rings.sweep.spec import is_sweep_file

    if is_sweep_file(args.protocol):
        sweep = load_sweep(args.protocol)
        runs = [Run(run.protocol, directory=".") for run in sweep.runs]
        print(
            f"{args.protocol}: valid sweep {sweep.name!r}. {len(sweep.runs)} runs over "
            f"{', '.join(sweep.axes)}, at most {sum(r.total_steps for r in runs)} steps in all:"
        )
        for spec, run in zip(sweep.runs, runs, strict=True):
            first = run.schedule.leg_plan(run.assembly.box_length)[0]
            direction = "compresses" if first["direction"] == 1 else "DECOMPRESSES"
            print(
                f"  {spec.name}: {run.assembly.n_monomers} monomers, rho_0 = "
                f"{run.assembly.density:.5f}, at most {run.total_steps} steps; the first "
                f"leg {direction} to {first['rho_to']:.5g}"
            )
        return 0
    if args.at_step is not None and args.source is None:
        raise ParameterError("--at-step", "needs --from RUN_DIR")
    run = Run(load_protocol(args.protocol), directory=".")
    assembly = run.assembly
    print(
        f"{args.protocol}: valid. {assembly.topology.n_rings} rings, {assembly.n_monomers} "
        f"monomers, rho_0 = {assembly.density:.5f}, at most {run.total_steps} steps:"
    )
    for line in _schedule_lines(run):
        print(line)
    print(_preparation_line(run.protocol["initial"]))
    if args.source is not None:
        plan = plan_fork(args.protocol, args.source, at_step=args.at_step)
        shared, counted = max(plan.labels), len(plan.rows["step"]) - 1
        steps = ", ".join(str(p.step) for p in plan.points)
        print(
            f"--from {args.source}: shares {shared} of the {counted} steps its checkpoint "
            f"counts; possible starts: {steps}. "
            f"A fork starts at step {plan.point.step}{_adopted(plan.differs)}, "
            f"{_to_go(run.total_steps, plan.point.step, plan.point.cursor)}."
        )
    return 0


def _preparation_line(initial):
    """What the preparation of a protocol's ``initial`` section does, in one line."""
    from openmm_rings.dynamics import segment_steps

    dt, time, travel = initial["timestep"], initial["equilibration_time"], initial["center_travel"]
    segment, steps = segment_steps(time, dt, travel), round(time / dt)
    stored = (f"; stored every {segment} steps, resumable" if travel > 0 or steps > segment
              else "")
    if travel == 0:
        return (f"  initial: Langevin dynamics at T = {initial['temperature']:g} for {time:g} "
                f"tau ({steps} steps of {dt:g}{stored}), then the quench")
    return (f"  initial: Langevin dynamics at T = {initial['temperature']:g}, {time:g} tau at a "
            f"time, until the ring centres have moved {travel:g} ring diameter(s) (rms; at "
            f"most {initial['max_equilibration_time']:g} tau, dt {dt:g}{stored}), then the "
            "quench")


def _adopted(differs):
    """What a fork at step 0 under other sections adopts (``""`` for a continuation)."""
    if not differs:
        return ""
    return f" (its prepared state; this protocol differs in {', '.join(differs)})"


def _to_go(total, step, cursor):
    """What a fork at ``step`` leaves to run, from its schedule cursor (a dict)."""
    if not cursor["done"]:
        return f"{total - step} steps or fewer to go"
    reached = [f"after {c} cycles of schedule[{item}]"
               for item, c in cursor["converged_cycles"].items() if c > 0]
    why = f" (limit cycle reached {', '.join(reached)})" if reached else ""
    return f"the schedule ends there{why}, nothing to run"


def _schedule_lines(run):
    """One line per schedule item: each leg's direction, densities and step count."""
    plan = run.schedule.leg_plan(run.assembly.box_length)
    word = {1: "compress", -1: "decompress"}
    lines = []
    for k, item in enumerate(run.schedule.items):
        legs = [leg for leg in plan if leg["item"] == k]
        first = [leg for leg in legs if leg["repetition"] == 0]
        second = [leg for leg in legs if leg["repetition"] == 1]

        def walk(of):
            return ", ".join(
                f"{word[leg['direction']]} {leg['rho_from']:.5g} -> {leg['rho_to']:.5g} "
                f"in {leg['steps']} steps"
                for leg in of
            )

        text = walk(first)
        if second and [g["direction"] for g in second] != [g["direction"] for g in first]:
            text += f"; then each time: {walk(second)}"
        label = f"schedule[{k}]"
        if "repeat" in item:
            label += f" (repeat {item['repeat']})"
        elif "until" in item:
            rule = item["until"]
            label += (
                f" (until a limit cycle: P at the probes changes by less than "
                f"{run.schedule.tolerance(rule):.3g} on {rule['consecutive']} consecutive "
                f"cycle(s), at most {rule['max_cycles']} cycles)"
            )
        if len(first) < len(legs):
            text += f"; {sum(leg['steps'] for leg in legs)} steps in all"
        lines.append(f"  {label}: {text}")
    if plan and plan[0]["direction"] == -1:
        lines.append(
            f"  note: the first leg decompresses (its target {plan[0]['rho_to']:.5g} lies "
            f"below rho_0 = {plan[0]['rho_from']:.5g})"
        )
    return lines


def _run(args):
    from openmm_rings.protocol import Run, fork

    # From here on SIGTERM (a batch scheduler's time limit) and SIGINT (Ctrl-C) raise
    # KeyboardInterrupt naming the signal: the run writes status.json = failed with it.
    signal.signal(signal.SIGTERM, _interrupt)
    signal.signal(signal.SIGINT, _interrupt)
    if args.at_step is not None and args.source is None:
        raise ParameterError("--at-step", "needs --from RUN_DIR")
    if args.source is not None:
        run = fork(args.protocol, args.out, args.source, args.at_step, platform=args.platform)
        _report_platform(run)
        from openmm_rings.io import load_checkpoint
        from openmm_rings.io.layout import CHECKPOINT_FILE

        origin = run.forked_from
        _, meta = load_checkpoint(run.directory / CHECKPOINT_FILE)
        print(
            f"{args.out}: forked from {args.source} at step {origin['step']}"
            f"{_adopted(origin.get('differs_in'))}; "
            f"{_to_go(run.total_steps, origin['step'], meta['cursor'])}"
        )
    else:
        run = Run.open(args.protocol, args.out, resume=args.resume, platform=args.platform)
        _report_platform(run)
    if run.complete:
        print(f"{args.out}: run already complete, nothing to do")
        return 0
    if args.resume:
        _report_resume(run, args.out)
    from openmm_rings.protocol.stop_notices import stop_notices

    with stop_notices(run):
        status = run.execute()
    print(
        f"{args.out}: {status['status']}, {status['steps']} steps, "
        f"{status['unconverged_steps']} not converged"
    )
    return 0 if status["unconverged_steps"] == 0 else 3


def _report_resume(run, out):
    """Print the step a resumed run continues from (its last checkpoint)."""
    from openmm_rings.io import load_checkpoint, read_observables
    from openmm_rings.io.layout import CHECKPOINT_FILE, OBSERVABLES_FILE

    checkpoint = run.directory / CHECKPOINT_FILE
    if not checkpoint.exists():
        equilibration = _equilibration_text(run.directory)
        print(f"{out}: stopped before step 0 was written: "
              + (f"the equilibration resumes from {equilibration}" if equilibration
                 else "no checkpoint yet, starting afresh"))
        return
    step = load_checkpoint(checkpoint)[1]["cursor"]["step"]
    try:
        rows = read_observables(run.directory / OBSERVABLES_FILE)["step"]
        written = int(rows[-1]) if len(rows) else step
    except (OSError, ValueError):  # a table cut mid-row: the resume truncates it anyway
        written = step
    redone = "" if written <= step else f", redoing step {written}" if written == step + 1 \
        else f", redoing steps {step + 1}-{written}"
    added = "".join(f"; new field {f} = {v!r} (its default)" for f, v in run.added_fields)
    print(
        f"{out}: resuming from step {step} of {run.total_steps} (the last checkpoint"
        f"{redone}); {run.total_steps - step} steps or fewer to go{added}",
        flush=True,
    )


def _report_platform(run):
    """Print the platform the run will use (its first line), or raise if it is absent."""
    from openmm_rings.platform import platform_report, select_platform

    select_platform(run.platform, run.assembly.n_monomers)  # ParameterError if absent
    print(platform_report(run.platform, run.assembly.n_monomers), flush=True)


def _sweep(args):
    from openmm_rings.sweep import load_sweep, make_client, run_sweep

    if args.at_step is not None and args.source is None:
        raise ParameterError("--at-step", "needs --from SWEEP_DIR")
    sweep = load_sweep(args.sweep)
    cluster = dict(sweep.cluster)
    if args.cluster:
        cluster["kind"] = args.cluster
    if args.dry_run:
        for run in sweep.runs:
            print(f"{run.name}: {run.parameters}")
        print(f"{len(sweep.runs)} runs")
        return 0
    if args.source is not None:
        from openmm_rings.sweep.extend import fork_runs

        for name, step, why in fork_runs(sweep, args.out, args.source, args.at_step):
            print(f"{name}: forked from {Path(args.source) / name} at step {step}"
                  if step is not None else f"{name}: not forked ({why})")
    with make_client(cluster, scheduler=args.scheduler, workers=args.workers) as client:
        rows = run_sweep(sweep, args.out, client, platform=args.platform)
    counts = {s: sum(r["status"] == s for r in rows) for s in ("done", "failed")}
    unfinished = len(rows) - counts["done"] - counts["failed"]
    print(
        f"{args.out}: {counts['done']} done, {unfinished} unfinished, "
        f"{counts['failed']} failed; summary in {args.out}/summary.csv"
    )
    return 0 if counts["done"] == len(rows) else 1


def _equilibration_text(directory):
    """A run directory's equilibration checkpoint in words, or '' where it has none:
    '<t> tau (<n> steps)', and how far the ring centres had moved where it says."""
    from openmm_rings.io import load_checkpoint
    from openmm_rings.io.layout import EQUILIBRATION_CHECKPOINT_FILE
    from openmm_rings.io.rundir import read_protocol

    path = Path(directory) / EQUILIBRATION_CHECKPOINT_FILE
    if not path.is_file():
        return ""
    try:
        meta = load_checkpoint(path)[1]
        initial = read_protocol(directory)["initial"]
        steps, travel = meta["steps"], float(meta.get("travel", "nan"))
        text = f"{steps * initial['timestep']:g} tau ({steps} steps)"
    except (OSError, ValueError, KeyError, TypeError):  # unreadable: a resume says why
        return f"{path.name}, unreadable"
    if math.isfinite(travel) and initial.get("center_travel"):  # stored since 2026-12-18
        text += (f", ring centres moved {travel:.2f} ring diameters (of the "
                 f"{initial['center_travel']:g} asked)")
    return text


def _run_line(directory):
    """The state of a run directory and one line on it, or None when it is not one."""
    from openmm_rings.io.layout import PROTOCOL_FILE, STATUS_FILE
    from openmm_rings.io.rundir import RunRecord, read_fork_origin, run_status

    record = RunRecord(directory)
    resume = f"resume: openmm-rings run {directory / PROTOCOL_FILE} --out {directory} --resume"
    if not record.has_observables:
        if (directory / STATUS_FILE).is_file() and (directory / PROTOCOL_FILE).is_file():
            # Stopped before its first step was written (while equilibrating).
            state = run_status(directory)
            equilibration = _equilibration_text(directory)
            stored = f", equilibration checkpoint at {equilibration}" if equilibration else ""
            if state == "running":
                return state, f"{directory}: running, preparing the initial state{stored}"
            return state, (f"{directory}: {state} before step 0 "
                           f"({record.status.get('error', 'no steps yet')}){stored}; {resume}")
        return None
    state, status, rows = record.state, record.status, record.observables
    line = f"{directory}: {state}"
    if len(rows["step"]):
        line += (
            f", step {rows['step'][-1]}/{status.get('expected_steps', '?')}, "
            f"cycle {rows['cycle'][-1]}, rho {rows['rho'][-1]:.5f}, P {rows['P'][-1]:.3e}, "
            f"{int((~rows['converged']).sum())} not converged"
        )
    meta = record.checkpoint_record[1]
    if state != "done" and meta:
        line += f", checkpoint at step {meta['cursor']['step']}"
        line += _limit_cycle_text(record)
    for block, cycle in status.get("limit_cycles", {}).items():
        line += (f", block {int(block) + 1}: limit cycle reached on its cycle {cycle}"
                 if cycle > 0 else f", block {int(block) + 1}: max_cycles ran out first")
    if "updated" in status:
        line += f", updated {status['updated']}"
    if state == "failed" and "error" in status:
        line += f" ({status['error']})"
    if state == "forked":
        origin = read_fork_origin(directory)
        line += f"; forked from {origin['source']} at step {origin['step']}, not run since"
    if state in ("failed", "stopped", "forked"):
        line += f"; {resume}"
    return state, line


def _limit_cycle_text(record):
    """The limit-cycle rule's standing at a run's checkpoint, or "" outside an until block."""
    from openmm_rings.protocol.schedule import Cursor, Schedule

    arrays, meta = record.checkpoint_record
    schedule = Schedule(record.protocol.get("schedule", []), None, len(arrays["ring_sizes"]))
    progress = schedule.limit_cycle_progress(Cursor(**meta["cursor"]))
    if progress is None:
        return ""
    recent = list(progress.changes.items())[-progress.consecutive:]
    if not recent:
        return f", block {progress.block + 1}: no cycle compared yet"
    cycles = "-".join(str(c) for c in dict.fromkeys((recent[0][0], recent[-1][0])))
    values = ", ".join(f"{change:.1e}" for _, change in recent)
    return (f", block {progress.block + 1}: largest probe change into its cycles {cycles} "
            f"{values}; {progress.quiet} in a row below {progress.tolerance:.1e} "
            f"({progress.consecutive} needed)")


def _sweep_lines(directory):
    """Lines on every run of a sweep directory, then a count of each state."""
    import yaml

    from openmm_rings.io.layout import SWEEP_FILE

    names = [run["name"] for run in yaml.safe_load((directory / SWEEP_FILE).read_text())["runs"]]
    counts = {}
    for name in names:
        run = directory / name
        known = _run_line(run) if run.is_dir() else None
        state, line = known or ("not started", f"{run}: not started")
        counts[state] = counts.get(state, 0) + 1
        yield line
    tally = ", ".join(f"{n} {state}" for state, n in counts.items())
    yield f"{directory}: sweep of {len(names)} runs: {tally}"


def _status(args):
    from openmm_rings.io.layout import OBSERVABLES_FILE, SWEEP_FILE

    bad = 0
    for directory in map(Path, args.runs):
        if (directory / SWEEP_FILE).is_file():
            for line in _sweep_lines(directory):
                print(line)
            continue
        known = _run_line(directory)
        if known is None:
            print(f"{directory}: not a run or sweep directory (no {OBSERVABLES_FILE} or "
                  f"{SWEEP_FILE})", file=sys.stderr)
            bad += 1
            continue
        print(known[1])
    return 2 if bad else 0


def _analyze(args):
    from openmm_rings.results.commands import analyze_run
    from openmm_rings.sweep.aggregate import aggregate, is_sweep_directory

    if is_sweep_directory(args.run_dir):
        path, rows = aggregate(args.run_dir)
        print(f"{path}: {len(rows)} groups of runs (means and spread over seeds)")
        return 0
    return analyze_run(args)




def _interrupt(signum, frame):
    raise KeyboardInterrupt(signal.Signals(signum).name)


def build_parser():
    """The argument parser of ``openmm-rings``."""
    parser = argparse.ArgumentParser(
        prog="openmm-rings",
        description="Athermal quasistatic compression of 2-D deformable ring polymers.",
    )
    commands = parser.add_subparsers(dest="command", required=True)
    demo = commands.add_parser(
        "demo", help="build a small assembly and print its energy and pressure"
    )
    demo.add_argument("--system", default="M0", help="parameter set: M0, K30, P30 (default M0)")
    demo.add_argument("--n-rings", type=int, default=16, help="number of rings (default 16)")
    demo.add_argument(
        "--mean-monomers", type=int, default=32, help="mean monomers per ring (default 32)"
    )
    demo.add_argument("--seed", type=int, default=1, help="random seed (default 1)")
    demo.add_argument(
        "--platform",
        default=None,
        help="OpenMM platform (default: fastest double precision present)",
    )
    demo.set_defaults(handler=_demo)

    validate = commands.add_parser(
        "validate", help="check a protocol or sweep file, run nothing"
    )
    validate.add_argument("protocol", help="protocol or sweep YAML file")
    validate.add_argument(
        "--from",
        dest="source",
        metavar="RUN_DIR",
        help="also check a fork of RUN_DIR (as run --from would start it) and list its steps",
    )
    validate.add_argument("--at-step", type=int, default=None, help="with --from: the step")
    validate.set_defaults(handler=_validate)

    run = commands.add_parser("run", help="run a protocol into a run directory")
    run.add_argument("protocol", help="protocol YAML file")
    run.add_argument("--out", required=True, help="run directory (must not exist unless --resume)")
    start = run.add_mutually_exclusive_group()
    start.add_argument("--resume", action="store_true", help="continue the run in --out")
    start.add_argument(
        "--from",
        dest="source",
        metavar="RUN_DIR",
        help="fork: start at a step of RUN_DIR that shares this protocol's schedule "
        "(system, initial, step and output must be equal; with --at-step 0 only system "
        "and initial: the run starts from RUN_DIR's prepared state)",
    )
    run.add_argument(
        "--at-step",
        type=int,
        default=None,
        help="with --from: the step to start from (default: the last one shared)",
    )
    run.add_argument(
        "--platform",
        default=None,
        help="OpenMM platform (default: the protocol's, else the fastest "
        "double-precision platform present for the system's size; named on the first line)",
    )
    run.set_defaults(handler=_run)

    status = commands.add_parser(
        "status",
        help="the state of run directories (running, stopped, forked, done, failed) and of every "
        "run of a sweep directory",
    )
    status.add_argument("runs", nargs="+", metavar="RUN_DIR",
                        help="run directories or sweep directories (`sweep --out`)")
    status.set_defaults(handler=_status)

    sweep = commands.add_parser("sweep", help="run a sweep of protocols on Dask")
    sweep.add_argument("sweep", help="sweep YAML file")
    sweep.add_argument("--out", required=True, help="sweep directory (one run directory each)")
    where = sweep.add_mutually_exclusive_group()
    where.add_argument("--scheduler", help="address of a running Dask scheduler")
    where.add_argument("--workers", type=int, help="LocalCluster workers (default: the file's)")
    where.add_argument(
        "--cluster",
        choices=("local", "slurm", "pbs"),
        help="cluster kind, overriding the file's cluster.kind",
    )
    sweep.add_argument("--platform", default=None, help="OpenMM platform for every run")
    sweep.add_argument("--dry-run", action="store_true", help="list the runs, run nothing")
    sweep.add_argument(
        "--from",
        dest="source",
        metavar="SWEEP_DIR",
        help="start each run not yet begun as a fork of the same-named run of SWEEP_DIR, "
        "at the last step they share (a sweep taken further: the shared steps are not redone)",
    )
    sweep.add_argument(
        "--at-step",
        type=int,
        default=None,
        help="with --from: fork every run at this step (0: from the namesake's prepared "
        "state, where step and output may differ: another minimizer from the same start)",
    )
    sweep.set_defaults(handler=_sweep)

    from openmm_rings.results.commands import add_analyze_parser, add_render_parser

    # A sweep directory is aggregated here, so that results need not know sweeps.
    add_analyze_parser(commands).set_defaults(handler=_analyze)
    add_render_parser(commands)
    return parser


def main(argv=None):
    """Entry point of the console script; returns the exit code."""
    args = build_parser().parse_args(argv)
    try:
        return args.handler(args)
    except ParameterError as err:
        print(f"openmm-rings: error: {err}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # the reader went away (``openmm-rings status DIR | head``): no traceback, and
        # stdout to devnull so that the interpreter's final flush does not raise again
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    except Exception as err:  # a KeyboardInterrupt an extension wrapped (SWIG: SystemError)
        stop = interruption(err)
        if stop is None:
            raise
        return _interrupted(args, stop)
    except KeyboardInterrupt as err:
        return _interrupted(args, err)


def _interrupted(args, err):
    """Say where an interrupted command leaves off; the exit code 130."""
    reason = f" by {err}" if str(err) else ""
    if args.command == "run":
        reason += (
            f"; continue from the last checkpoint with: openmm-rings run "
            f"{args.protocol} --out {args.out} --resume"
        )
    print(f"openmm-rings: interrupted{reason}", file=sys.stderr)
    return 130


if __name__ == "__main__":
    sys.exit(main())
