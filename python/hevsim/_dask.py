"""Parameter sweeps on a dask.distributed cluster (hevsim.sweep is the public name): ``hevsim.sweep(spec, client=None)`` and
``python3 -m hevsim.sweep SPEC [--scheduler ADDRESS] [--workers N] [--out DIR] [--json]``.

The spec is the TOML file of ``hevsim sweep`` (data/sweeps/*.toml). The C++ expands it into its
variants (hevsim._core.load_sweep: the same expansion as the CLI) and formats the table
(sweep_outputs: the CLI's sweep_csv and sweep_json), so that Python only distributes the runs:
one Dask task per row, "run job i" (variant i // cycles on cycle i % cycles), each on a fresh
vehicle in a worker process. Rows are placed by their index, so the table is the CLI's, byte for
byte, whatever the order the tasks finish in; a variant whose data is refused is a row with its
error. A worker lost mid-sweep costs only the tasks it held: the scheduler runs them again on
another worker (rows already received are kept by the client).

Workers load the spec themselves, from its path: on a cluster of several machines they must see
the same files at the same paths (a shared file system, or the same checkout and data at the
same place) and import the same hevsim. Each task carries the spec file's SHA-256 and a worker
refuses a spec whose bytes differ from the client's.
"""

import argparse
import hashlib
import os
import sys
import time
import uuid
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Union

from . import _core
from ._errors import DataError

__all__ = ["SweepResult", "sweep", "main"]


@dataclass(frozen=True)
class SweepResult:
    """A sweep's table: ``csv`` (the text of ``sweep.csv``), ``json`` (``sweep.json`` as Python
    objects; ``json_text`` its text), ``rows`` (:class:`hevsim.SweepRow`, in table order) and
    ``seconds`` (wall time of the runs, from the first submission to the last row)."""

    csv: str
    json: Dict[str, Any] = field(repr=False)
    json_text: str = field(repr=False)
    rows: List[Any] = field(repr=False)
    seconds: float = 0.0

    def dataframe(self):
        """The table as a pandas DataFrame (needs pandas)."""
        import io
        import pandas
        return pandas.read_csv(io.StringIO(self.csv), float_precision="round_trip")  # the exact doubles


# Per worker process: the specs loaded so far, by (path, digest) (a task is one run; loading the
# spec once per process keeps the per-task cost to the run itself).
_loaded: Dict[tuple, Any] = {}


def _digest(path: str) -> str:
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def run_job(spec_path: str, digest: str, job: int):
    """One run of a sweep, in a worker: row ``job`` of the table (a :class:`hevsim.SweepRow`)."""
    spec = _loaded.get((spec_path, digest))
    if spec is None:
        if _digest(spec_path) != digest:
            raise DataError(f"{spec_path}: the worker's copy of the spec differs from the client's "
                            "(workers must see the same files at the same paths)", file=spec_path)
        spec = _loaded[(spec_path, digest)] = _core.load_sweep(spec_path)
    return _core.sweep_job(spec, job)


def _progress_printer(stream=None) -> Callable[[int, int], None]:
    """A progress display on stderr: a bar on a terminal, else a line at every tenth of the runs."""
    stream = stream or sys.stderr
    tty = stream.isatty()
    state = {"shown": -1}

    def show(done: int, total: int) -> None:
        if tty:
            width = 40
            filled = width * done // total if total else width
            stream.write(f"\r[{'#' * filled}{' ' * (width - filled)}] {done}/{total}")
            if done == total:
                stream.write("\n")
        else:
            tenth = 10 * done // total if total else 10
            if tenth == state["shown"]:
                return
            state["shown"] = tenth
            stream.write(f"sweep: {done}/{total} runs\n")
        stream.flush()

    return show


def sweep(spec: Union[str, os.PathLike], client=None, *, workers: Optional[int] = None,
          out: Optional[Union[str, os.PathLike]] = None,
          progress: Union[bool, Callable[[int, int], None]] = True) -> SweepResult:
    """Runs a sweep spec's variants as tasks on a dask.distributed cluster.

    ``client``: a ``distributed.Client`` (any scheduler: ``Client("tcp://host:8786")``), or
    ``None`` for a ``LocalCluster`` of ``workers`` worker processes (default: the cores), one
    thread each, started and closed here. ``out``: a folder for ``sweep.csv`` and ``sweep.json``
    (as ``hevsim sweep --out``). ``progress``: ``True`` shows it on stderr, ``False`` not, or a
    callable ``(done, total)`` called as rows arrive.

    Returns a :class:`SweepResult` whose ``csv`` is ``hevsim sweep``'s table byte for byte.
    Raises :class:`hevsim.DataError` for a spec the loader refuses (its file, line and key).
    """
    # The table names the spec as given (sweep.json's "spec", as `hevsim sweep SPEC` does); the
    # workers get its absolute path (their working folder may be another).
    spec_obj = _core.load_sweep(os.fspath(spec))  # refused here, on the client, before any task
    spec_path = os.path.abspath(os.fspath(spec))
    digest = _digest(spec_path)
    total = spec_obj.runs
    show = _progress_printer() if progress is True else (progress or None)

    own_cluster = None
    if client is None:
        from distributed import Client, LocalCluster
        # Worker processes, one thread each (a run holds its thread; processes also isolate a
        # crash). The scheduler's HTTP server on a free port, not on 8787 (often taken).
        own_cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                                   dashboard_address=":0")
        client = Client(own_cluster)
    try:
        from distributed import as_completed
        tag = uuid.uuid4().hex[:12]  # keys unique to this sweep: a rerun is never served old results
        start = time.perf_counter()
        # One map call (submitting a task at a time costs a round trip each on a big sweep).
        futures = client.map(run_job, [spec_path] * total, [digest] * total, range(total),
                             key=[f"hevsim-sweep-{tag}-{j}" for j in range(total)], pure=False)
        index = {f.key: j for j, f in enumerate(futures)}
        rows: List[Any] = [None] * total
        done = 0
        if show:
            show(0, total)
        for fut in as_completed(futures):
            j = index[fut.key]
            rows[j] = fut.result()  # a task's own exception (not a refused variant: that is a row) stops the sweep
            fut.release()
            done += 1
            if show:
                show(done, total)
        seconds = time.perf_counter() - start
    finally:
        if own_cluster is not None:
            client.close()
            own_cluster.close()

    cycles = len(spec_obj.cycles)
    for j, r in enumerate(rows):
        if r.variant != j // cycles:
            raise RuntimeError(f"sweep: row {j} holds variant {r.variant}, expected {j // cycles}")
    csv, json_text, json = _core.sweep_outputs(spec_obj, rows)
    if out is not None:
        os.makedirs(out, exist_ok=True)
        _core.write_file_atomic(os.path.join(out, "sweep.csv"), csv)
        _core.write_file_atomic(os.path.join(out, "sweep.json"), json_text)
    return SweepResult(csv, json, json_text, rows, seconds)


def main(argv: Optional[List[str]] = None) -> int:
    p = argparse.ArgumentParser(prog="python3 -m hevsim.sweep",
                                description="Run the variants of a sweep spec (TOML) on a dask.distributed cluster; "
                                            "prints the table of `hevsim sweep` (CSV, or JSON with --json).")
    p.add_argument("spec", help="sweep spec file (e.g. data/sweeps/example.toml)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a Dask scheduler's address (tcp://host:8786); default: a local cluster of worker processes")
    p.add_argument("--workers", type=int, metavar="N", help="worker processes of the local cluster (default: the cores)")
    p.add_argument("--out", metavar="DIR", help="folder for sweep.csv and sweep.json")
    p.add_argument("--json", action="store_true", help="print as JSON")
    a = p.parse_args(argv)
    if a.workers is not None and a.workers < 1:
        p.error(f"--workers: expected a whole number of at least 1, found {a.workers}")
    if a.scheduler and a.workers is not None:
        p.error("--workers is for the local cluster, not with --scheduler")
    client = None
    try:
        if a.scheduler:
            from distributed import Client
            client = Client(a.scheduler)
        result = sweep(a.spec, client, workers=a.workers, out=a.out)
    except DataError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    finally:
        if client is not None:
            client.close()
    sys.stdout.write(result.json_text if a.json else result.csv)
    print(f"sweep: {len(result.rows)} runs in {result.seconds:.2f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
