"""A sweep on a LocalCluster of 2 workers: completion, a killed worker, a second invocation."""

import io
import os
import signal
import threading
import time

import numpy as np
import pytest

from openmm_rings.io import read_observables
from openmm_rings.protocol.observe import COLUMNS
from openmm_rings.sweep import load_sweep, make_client, run_sweep, run_task

SWEEP = "base: base.yaml\naxes: {seed: [1, 2, 3]}\ncluster: {kind: local, workers: 2}\n"


@pytest.fixture
def sweep(tmp_path, tiny_sweep_base):
    (tmp_path / "base.yaml").write_text(tiny_sweep_base)
    (tmp_path / "sweep.yaml").write_text(SWEEP)
    return load_sweep(tmp_path / "sweep.yaml")


def _kill_a_busy_worker(client, directory, stop):
    """SIGKILL the worker process running some task once its run has a few rows."""
    pids = client.run(os.getpid)
    while not stop.is_set():
        for worker, keys in client.processing().items():
            for key in keys:
                name = key.split("-", 2)[2]
                table = directory / name / "observables.csv"
                if table.exists() and table.read_text().count("\n") > 5:  # past step 3
                    os.kill(pids[worker], signal.SIGKILL)
                    return name
        time.sleep(0.01)
    return None


def test_sweep_survives_a_killed_worker_and_reruns_as_no_op(sweep, tmp_path):
    out = tmp_path / "out"
    killed = {}
    with make_client(sweep.cluster) as client:
        stop = threading.Event()
        killer = threading.Thread(
            target=lambda: killed.setdefault("run", _kill_a_busy_worker(client, out, stop))
        )
        killer.start()
        rows = run_sweep(sweep, out, client, stream=io.StringIO())
        stop.set()
        killer.join()
        assert [r["status"] for r in rows] == ["done"] * 3
        assert killed["run"] is not None
        log = io.StringIO()
        again = run_sweep(sweep, out, client, stream=log)
    assert "3 already done, 0 to run" in log.getvalue()
    assert [r["status"] for r in again] == ["done"] * 3
    summary = (out / "summary.csv").read_text().splitlines()
    assert summary[0].startswith(
        "run,seed,status,steps,wall_s,rho_J,Z_J,rho_J_held,Z_P_ref,rho_b,loop_area")
    assert len(summary) == 4
    name = killed["run"]
    run = next(r for r in sweep.runs if r.name == name)
    run_task(run.protocol, str(tmp_path / "reference"))
    resumed = read_observables(out / name / "observables.csv")
    reference = read_observables(tmp_path / "reference" / "observables.csv")
    for column in COLUMNS:
        if column != "wall_s":
            np.testing.assert_array_equal(resumed[column], reference[column], err_msg=column)


def test_aggregate_over_seeds(tmp_path):
    """Means and spread over seeds, grouped by the other axes, from summary.csv."""
    from openmm_rings.cli import main
    from openmm_rings.sweep.aggregate import aggregate

    (tmp_path / "sweep.yaml").write_text("name: s\naxes: [system, seed]\nruns: []\n")
    (tmp_path / "summary.csv").write_text(
        "run,system,seed,status,steps,wall_s,rho_J,Z_J,rho_b,loop_area\n"
        "a,M0,1,done,10,1.0,0.10;0.11,3.0;3.2,0.12;0.13,0.5\n"
        "b,M0,2,done,10,1.0,0.12;0.13,3.4;3.6,0.14;0.15,0.7\n"
        "c,K30,1,failed,3,1.0,,,,\n")
    path, rows = aggregate(tmp_path)
    m0 = next(r for r in rows if r["system"] == "M0")
    assert (m0["runs"], m0["done"]) == (2, 2)
    assert m0["rho_J_first_mean"] == pytest.approx(0.11, rel=1e-12)
    assert m0["rho_J_last_std"] == pytest.approx(np.std([0.11, 0.13], ddof=1), rel=1e-12)
    assert m0["Z_J_first_mean"] == pytest.approx(3.2, rel=1e-12)
    assert m0["loop_area_mean"] == pytest.approx(0.6, rel=1e-12)
    k30 = next(r for r in rows if r["system"] == "K30")
    assert k30["done"] == 0 and np.isnan(k30["rho_J_first_mean"])
    # a summary from before the held rho_J existed: its columns aggregate to NaN
    assert np.isnan(m0["rho_J_held_first_mean"]) and np.isnan(m0["Z_P_ref_last_std"])
    assert main(["analyze", str(tmp_path)]) == 0
    assert path.read_text().startswith("system,runs,done,")
