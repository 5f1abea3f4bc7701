"""The engine's backends give the same results in spec order; a dead worker loses no run."""

import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from drake_carry.errors import BadInput
from drake_carry.study.data import Dataset
from drake_carry.sweep.engine import PoolEngine, SerialEngine, engine_for
from drake_carry.sweep.rows import RowFile, RunSpec
from drake_carry.sweep.sweep import run_sweep
from drake_carry.table_model.generation import GeneratorSettings
from drake_carry.table_model.ioc_evaluation import InnerSolver
from drake_carry.table_model.weights import PAPER_WEIGHTS
from tests.sweep import workload


def test_engine_for_picks_the_backend(monkeypatch):
    monkeypatch.delenv("DRAKE_CARRY_SCHEDULER", raising=False)
    assert isinstance(engine_for(1), SerialEngine)
    with engine_for(2) as pool:
        assert isinstance(pool, PoolEngine) and pool.workers == 2
    with pytest.raises(BadInput, match="--workers"):
        engine_for(0)


def test_serial_results_come_in_spec_order_with_each_arrival_seen():
    seen = []
    assert SerialEngine().map(workload.square, [1, 2, 3], lambda i, r: seen.append((i, r))) \
        == [1, 4, 9]
    assert seen == [(0, 1), (1, 4), (2, 9)]


def test_a_pool_worker_that_dies_has_its_runs_redone(tmp_path):
    out = tmp_path / "runs.csv"
    marker = str(tmp_path / "killed_once")
    with PoolEngine(2) as pool:
        results = pool.map(workload.square_killing_once, [(x, marker) for x in range(6)])
        assert results == [x * x for x in range(6)]
        rows = run_sweep(workload.counted, [RunSpec("counted", {"x": x, "folder": str(tmp_path)})
                                            for x in range(4)], pool, out).rows
    assert [row["square"] for row in rows] == [0, 1, 4, 9]
    assert len(RowFile(out).rows) == 4


@pytest.mark.slow
def test_a_dask_cluster_gives_the_in_process_results():
    distributed = pytest.importorskip("distributed")
    coarse = GeneratorSettings(n_intervals=12)
    trajectories = Dataset().trajectories()[:3]
    serial = InnerSolver(coarse).solve(PAPER_WEIGHTS, trajectories)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            engine_for(scheduler=cluster.scheduler_address) as dask:
        assert dask.workers == 2
        remote = InnerSolver(coarse, dask).solve(PAPER_WEIGHTS, trajectories)
    assert [c.measured.name for c in remote] == [c.measured.name for c in serial]
    for a, b in zip(serial, remote):
        assert (a.d_xy, a.d_theta, a.d_xy_time, a.generated.duration_s) == \
            (b.d_xy, b.d_theta, b.d_xy_time, b.generated.duration_s)
        assert (a.generated.states == b.generated.states).all()


@pytest.mark.slow
def test_a_dask_worker_killed_mid_sweep_loses_no_run(tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster, \
            engine_for(scheduler=cluster.scheduler_address) as dask:
        pids = list(dask.client.run(os.getpid).values())
        started = threading.Event()

        def kill_one_worker() -> None:
            started.wait(60)
            time.sleep(0.2)  # the next tasks are running on both workers
            os.kill(pids[0], signal.SIGKILL)

        killer = threading.Thread(target=kill_one_worker)
        killer.start()
        results = dask.map(workload.slow_square, list(range(8)),
                           lambda index, result: started.set())
        killer.join()
    assert results == [x * x for x in range(8)]


def test_pool_workers_exit_when_their_parent_is_killed(tmp_path):
    """A sweep killed by SIGTERM (no clean shutdown) leaves no worker computing."""
    script = ("import sys; from drake_carry.sweep.engine import PoolEngine; "
              "from tests.sweep import workload; "
              f"PoolEngine(2).map(workload.pid_then_sleep, [({str(tmp_path)!r}, 60.0)] * 2)")
    parent = subprocess.Popen([sys.executable, "-c", script], cwd=Path(__file__).parents[2])
    deadline = time.monotonic() + 60.0
    while len(list(tmp_path.glob("pid_*"))) < 2 and time.monotonic() < deadline:
        time.sleep(0.2)
    workers = [int(p.name.removeprefix("pid_")) for p in tmp_path.glob("pid_*")]
    assert len(workers) == 2
    parent.send_signal(signal.SIGTERM)
    parent.wait(timeout=10)

    def alive(pid: int) -> bool:  # a zombie (exited, not yet reaped) is not
        try:
            return Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0] != "Z"
        except FileNotFoundError:
            return False

    deadline = time.monotonic() + 10.0
    while any(alive(pid) for pid in workers) and time.monotonic() < deadline:
        time.sleep(0.2)
    assert not any(alive(pid) for pid in workers)
