"""vbi.sweep(case, vary=...) returns the CLI's sweep.csv for the same grid, byte for byte, run
by local threads or as Dask tasks (client=...), with failed points kept as rows. The Dask
tests need python3-distributed and are skipped, saying so, without it."""

import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

import vbi

REPO = Path(__file__).resolve().parents[2]
TABLE1 = str(REPO / "cases" / "moving_load_ss.toml")
CLI = os.environ.get("VBI_CLI", str(REPO / "build" / "release" / "bin" / "vbi"))

# 3 speeds x 2 forces, the first key slowest; the CLI gets the same values as lists.
VARY = {"load.speed": [10, 20, 35], "load.force": [1000, 2000]}
VARY_CLI = ["--vary", "load.speed=10,20,35", "--vary", "load.force=1000,2000"]


def cli_sweep(tmp_path, *args):
    if not Path(CLI).exists():
        pytest.skip(f"no vbi CLI at {CLI} (set VBI_CLI)")
    out = tmp_path / "cli"
    r = subprocess.run([CLI, "sweep", TABLE1, *args, "-j", "1", "-q", "-o", str(out)], capture_output=True, text=True,
                       env={**os.environ, "OPENBLAS_NUM_THREADS": "1"})
    assert r.returncode in (0, 3), r.stderr  # 3: some point failed, which has its row
    return (out / "sweep.csv").read_text()


def test_vary_table_is_the_cli_sweep_csv_byte_for_byte(tmp_path):
    table = vbi.sweep(TABLE1, vary=VARY, jobs=2)
    assert table.to_csv() == cli_sweep(tmp_path, *VARY_CLI)
    assert len(table) == 6
    assert table["load.speed"].tolist() == [10, 10, 20, 20, 35, 35]
    assert table["load.force"].tolist() == [1000, 2000] * 3
    assert table["status"] == ["ok"] * 6
    # Linear in the force: the impact factor is the same for both forces at each speed.
    impact = table["midspan_impact_factor"]
    assert impact[0::2].tolist() == impact[1::2].tolist()
    table.to_csv(tmp_path / "again.csv")
    assert (tmp_path / "again.csv").read_text() == table.to_csv()


def test_a_failed_point_keeps_its_row_with_the_reason(tmp_path):
    vary = {"integrator.max_steps": [1000, 1000000]}
    table = vbi.sweep(TABLE1, overrides=["integrator.method=adams"], vary=vary)
    assert table["status"] == ["failed", "ok"]
    assert "more than 1000 integrator steps (integrator.max_steps)" in table["message"][0]
    assert [row["status"] for row in table.failed()] == ["failed"]
    assert table.to_csv() == cli_sweep(tmp_path, "--set", "integrator.method=adams",
                                       "--vary", "integrator.max_steps=1000,1000000")


def test_vary_values_are_checked_before_anything_runs():
    with pytest.raises(ValueError, match="load.speed"):  # not a number: a table labels points by number
        vbi.sweep(TABLE1, vary={"load.speed": [10, "fast"]})
    with pytest.raises(vbi.CaseError, match="load.speed"):  # a number, but not a speed
        vbi.sweep(TABLE1, vary={"load.speed": [10, "3 kg"]})
    with pytest.raises(TypeError, match="either key and values, or vary"):
        vbi.sweep(TABLE1, "load.speed", [10], vary=VARY)
    with pytest.raises(TypeError, match="go with vary="):
        vbi.sweep(TABLE1, "load.speed", [10], client=object())


def test_progress_counts_every_point():
    seen = []
    vbi.sweep(TABLE1, vary=VARY, progress=lambda done, total: seen.append((done, total)))
    assert seen == [(k, 6) for k in range(1, 7)]


# ---- Dask ----------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def client():
    distributed = pytest.importorskip(
        "distributed", reason="dask.distributed is not installed (apt-get install python3-distributed): Dask tests skipped")
    # Two worker processes, one thread each: the LocalCluster(n_workers=2, processes=True).
    with distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None,
                                  silence_logs=50) as cluster, distributed.Client(cluster) as c:
        yield c


def test_dask_sweep_equals_the_cli_sweep(client, tmp_path):
    seen = []
    table = vbi.sweep(TABLE1, vary=VARY, client=client, progress=lambda done, total: seen.append(done))
    assert table.to_csv() == cli_sweep(tmp_path, *VARY_CLI)
    assert seen == list(range(1, 7))


def test_dask_sweep_completes_identically_when_a_worker_is_killed(client, tmp_path):
    # 16 Adams-method crossings (about 0.1 s each): the kill lands while most are still to run.
    vary = {"load.speed": [30 + 2 * k for k in range(16)]}
    overrides = ["integrator.method=adams"]
    pids = client.run(os.getpid)
    killed = []

    def kill_one_worker(done, total):
        if done == 2 and not killed:
            pid = next(iter(pids.values()))
            os.kill(pid, signal.SIGKILL)
            killed.append(pid)

    table = vbi.sweep(TABLE1, overrides=overrides, vary=vary, client=client, progress=kill_one_worker)
    assert killed, "the worker was not killed"
    assert table["status"] == ["ok"] * 16
    speeds = ",".join(str(v) for v in vary["load.speed"])
    assert table.to_csv() == cli_sweep(tmp_path, "--set", "integrator.method=adams", "--vary", f"load.speed={speeds}")
    client.wait_for_workers(2, timeout=60)  # the nanny restarted it; later tests have two again
    assert killed[0] not in client.run(os.getpid).values()


def test_dask_failed_point_keeps_its_row_with_the_reason(client, tmp_path):
    table = vbi.sweep(TABLE1, overrides=["integrator.method=adams"], vary={"integrator.max_steps": [1000, 1000000]},
                      client=client)
    assert table["status"] == ["failed", "ok"]
    assert "more than 1000 integrator steps" in table["message"][0]
    assert table.to_csv() == cli_sweep(tmp_path, "--set", "integrator.method=adams",
                                       "--vary", "integrator.max_steps=1000,1000000")


@pytest.fixture
def threaded_client():
    distributed = pytest.importorskip(
        "distributed", reason="dask.distributed is not installed (apt-get install python3-distributed): Dask tests skipped")
    # Workers in this process: a patched vbi._run_point_batch is what their tasks call.
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=2, dashboard_address=None) as c:
        yield c


def test_dask_batches_lost_by_the_cluster_run_again_to_the_same_table(threaded_client, tmp_path, monkeypatch):
    # Each batch's first task fails as a lost worker's would (the exception comes from the task,
    # not from a point): vbi.sweep submits it again and the table is the CLI's, no error rows.
    real = vbi._run_point_batch
    failed_once = set()

    def flaky(source, text, overrides, points):
        key = repr(points)
        if key not in failed_once:
            failed_once.add(key)
            raise RuntimeError("simulated: the worker holding this task died")
        return real(source, text, overrides, points)

    monkeypatch.setattr(vbi, "_run_point_batch", flaky)
    table = vbi.sweep(TABLE1, vary=VARY, client=threaded_client)
    assert failed_once, "no task failed: the test did not test the retry"
    assert table["status"] == ["ok"] * 6
    assert table.to_csv() == cli_sweep(tmp_path, *VARY_CLI)


def test_dask_points_lost_every_time_raise_one_error_naming_them(threaded_client, monkeypatch):
    def always(source, text, overrides, points):
        raise RuntimeError("simulated: the cluster keeps losing this task")

    monkeypatch.setattr(vbi, "_run_point_batch", always)
    with pytest.raises(RuntimeError, match=r"lost grid points \[0, 1, 2, 3, 4, 5\] 3 times"):
        vbi.sweep(TABLE1, vary=VARY, client=threaded_client)


def test_stats_are_the_cli_stats_csv_to_twelve_digits(tmp_path):
    # The same grid through vbi sweep --stats --stats-over load.speed: the statistics over the
    # speeds, one group per force. The CLI works from full doubles, the table from sweep.csv's
    # 12 significant digits: each value carries 5e-13 of the largest |value| (scale), which a
    # small spread amplifies in std (relative error ~ scale × 5e-13 / std). Asserted:
    # |a − b| ≤ 1e-10 |b| + 1e-11 scale.
    table = vbi.sweep(TABLE1, vary=VARY, jobs=2)
    cli_sweep(tmp_path, *VARY_CLI, "--stats", "--stats-over", "load.speed")
    import csv
    with open(tmp_path / "cli" / "stats.csv", newline="") as f:
        cli_rows = list(csv.DictReader(f))
    mine = table.stats(over="load.speed")
    assert len(mine) == len(cli_rows) > 0
    for a, b in zip(mine, cli_rows):
        assert a["quantity"] == b["quantity"] and float(a["load.force"]) == float(b["load.force"])
        assert a["runs"] == int(b["runs"]) == 3 and a["n"] == int(b["n"])
        scale = max(abs(float(b["min"])), abs(float(b["max"]))) if b["n"] != "0" else 0.0
        for k in ("mean", "std", "min", "p5", "p50", "p95", "max"):
            x, y = a[k], float(b[k])
            assert (x != x and y != y) or abs(x - y) <= 1e-10 * abs(y) + 1e-11 * scale, (a["quantity"], k, x, y)
    with pytest.raises(ValueError, match="over="):
        table.stats()  # two keys, no seed: which one?
