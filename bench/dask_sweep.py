"""Throughput of a sweep on Dask (two local worker processes) against `hevsim sweep --threads 2`.

    PYTHONPATH=build/python /usr/bin/python3 bench/dask_sweep.py [--spec FILE] [--repeat N] [--build DIR]

Times, best of N (default 3), on one machine:
  - `hevsim sweep SPEC --threads 2` (the whole command: loading, the runs, the table);
  - hevsim.sweep(SPEC, client) on a LocalCluster of 2 worker processes, 1 thread each, already
    started (the runs and the table; the cluster's start is timed on its own);
  - Dask's own cost of a task: 1000 tasks that do nothing on the same cluster.
The per-run scheduling overhead is the Dask sweep's worker time beyond the threads' over the
runs: (T_dask - T_threads) x 2 workers / runs. Checks that both give the same table.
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
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--build", default=str(REPO / "build"))
    a = p.parse_args()
    sys.path.insert(0, str(pathlib.Path(a.build) / "python"))
    import hevsim
    from distributed import Client, LocalCluster

    spec = os.path.abspath(a.spec)
    runs = hevsim.load_sweep(spec).runs
    exe = str(pathlib.Path(a.build) / "hevsim")

    cli_times, cli_csv = [], None
    for _ in range(a.repeat):
        t = time.perf_counter()
        cli_csv = subprocess.run([exe, "sweep", spec, "--threads", "2"], check=True, capture_output=True).stdout
        cli_times.append(time.perf_counter() - t)

    t = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")
    client = Client(cluster)
    start_s = time.perf_counter() - t
    try:
        t = time.perf_counter()
        first = hevsim.sweep(spec, client, progress=False)  # workers import hevsim and load the spec
        first_s = time.perf_counter() - t
        dask_times = []
        for _ in range(a.repeat):
            t = time.perf_counter()
            r = hevsim.sweep(spec, client, progress=False)
            dask_times.append(time.perf_counter() - t)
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
    print(f"spec {os.path.relpath(spec, REPO)}: {runs} runs, best of {a.repeat}, {os.cpu_count()} cores")
    print(f"hevsim sweep --threads 2:        {tc:7.3f} s  ({runs / tc:6.1f} runs/s)")
    print(f"hevsim.sweep on 2 Dask workers:  {td:7.3f} s  ({runs / td:6.1f} runs/s, {td / tc:.2f} x the threads' time)")
    print(f"  first sweep on a fresh cluster: {first_s:7.3f} s (workers import hevsim, load the spec)")
    print(f"  LocalCluster(2 processes) start: {start_s:6.3f} s")
    print(f"scheduling overhead per run: {(td - tc) * 2 / runs * 1000:.1f} ms of worker time "
          f"((T_dask - T_threads) x 2 / runs); a no-op Dask task: {min(noop) * 1000:.2f} ms")
    print("tables: identical")


if __name__ == "__main__":
    main()
