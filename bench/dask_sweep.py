"""Throughput of a sweep on Dask (two local worker processes) against `hevsim sweep --threads 2`.

    PYTHONPATH=build/python /usr/bin/python3 bench/dask_sweep.py [--spec FILE] [--repeat N] [--build DIR]

Times, best and median of N (default 5, the two interleaved), on one machine:
  - `hevsim sweep SPEC --threads 2` (the whole command: loading, the runs, the table);
  - hevsim.sweep(SPEC, client) on a LocalCluster of 2 worker processes, 1 thread each, already
    started (the runs and the table; the cluster's start is timed on its own);
  - Dask's own cost of a task: 1000 tasks that do nothing on the same cluster.
The per-run scheduling overhead, two ways: the Dask sweep's worker time beyond the threads'
over the runs, (T_dask - T_threads) x 2 workers / runs (needs a quiet machine), and from Dask's
task stream, (2 x T_dask - the tasks' compute time) / runs (the same sweep's own figures, so
less hurt by a busy machine). Checks that both give the same table.
Run it on an otherwise idle machine (both cores).
"""
import argparse
import os
import pathlib
import subprocess
import sys
import time

REPO = pathlib.Path(__file__).resolve().parents[1]


def _noop(i):
    return i


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--spec", default=str(REPO / "bench" / "dask_sweep.toml"))
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--build", default=str(REPO / "build"))
    a = p.parse_args()
    sys.path.insert(0, str(pathlib.Path(a.build) / "python"))
    import hevsim
    from distributed import Client, LocalCluster, get_task_stream

    spec = os.path.abspath(a.spec)
    runs = hevsim.load_sweep(spec).runs
    exe = str(pathlib.Path(a.build) / "hevsim")

    t = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
    client = Client(cluster)
    start_s = time.perf_counter() - t
    try:
        t = time.perf_counter()
        first = hevsim.sweep(spec, client, progress=False)  # workers import hevsim and load the spec
        first_s = time.perf_counter() - t
        # Interleaved, so that a slow spell of the machine weighs on both alike.
        cli_times, dask_times, overheads = [], [], []
        for _ in range(a.repeat):
            t = time.perf_counter()
            cli_csv = subprocess.run([exe, "sweep", spec, "--threads", "2"], check=True, capture_output=True).stdout
            cli_times.append(time.perf_counter() - t)
            with get_task_stream(client) as stream:
                t = time.perf_counter()
                r = hevsim.sweep(spec, client, progress=False)
                dask_times.append(time.perf_counter() - t)
            # The workers' time in the runs themselves (Dask's "compute" intervals of the tasks):
            # the rest of 2 x wall time is scheduling, transfer and idling.
            compute = sum(ss["stop"] - ss["start"] for task in stream.data for ss in task["startstops"]
                          if ss["action"] == "compute")
            overheads.append((2 * dask_times[-1] - compute) / runs)
            assert r.csv.encode() == cli_csv, "the Dask sweep's table differs from hevsim sweep's"
        assert first.csv == r.csv
        noop = []
        for _ in range(a.repeat):
            t = time.perf_counter()
            client.gather(client.map(_noop, range(1000), pure=False))
            noop.append((time.perf_counter() - t) / 1000)
    finally:
        client.close()
        cluster.close()

    tc, td = min(cli_times), min(dask_times)
    med = lambda xs: sorted(xs)[len(xs) // 2]
    print(f"spec {os.path.relpath(spec, REPO)}: {runs} runs, {a.repeat} times each, {os.cpu_count()} cores, load {os.getloadavg()[0]:.1f}")
    print(f"hevsim sweep --threads 2:        best {tc:7.3f} s  ({runs / tc:6.1f} runs/s), median {med(cli_times):.3f} s")
    print(f"hevsim.sweep on 2 Dask workers:  best {td:7.3f} s  ({runs / td:6.1f} runs/s, {td / tc:.2f} x the threads' time), "
          f"median {med(dask_times):.3f} s")
    print(f"  first sweep on a fresh cluster: {first_s:7.3f} s (workers import hevsim, load the spec)")
    print(f"  LocalCluster(2 processes) start: {start_s:6.3f} s")
    print(f"scheduling overhead per run: {(td - tc) * 2 / runs * 1000:.1f} ms of worker time from the best times "
          f"((T_dask - T_threads) x 2 / runs); {med(overheads) * 1000:.1f} ms (median; best {min(overheads) * 1000:.1f}) "
          f"from the task stream ((2 x T_dask - the tasks' compute time) / runs); a no-op Dask task: "
          f"{min(noop) * 1000:.2f} ms")
    print("tables: identical")


if __name__ == "__main__":
    main()
