"""Sweeps on a dask.distributed cluster: the table of `hevsim sweep` byte for byte (sweep.csv and
sweep.json), refused variants as rows with their error, a bad spec refused with its place, and a
worker killed mid-sweep still giving the complete, identical table."""
import os
import signal
import subprocess
import sys

import pytest
from distributed import Client, LocalCluster

import hevsim
from conftest import DATA, HERE, REPO, cli, executable


def _cluster():
    return LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0")


@pytest.fixture(scope="module")
def client():
    cluster = _cluster()
    c = Client(cluster)
    yield c
    c.close()
    cluster.close()


def cli_sweep(spec, out):
    cli("sweep", spec, "--threads", 2, "--out", out)
    return (out / "sweep.csv").read_bytes(), (out / "sweep.json").read_bytes()


def test_sweep_equals_cli(client, tmp_path):
    spec = DATA / "sweeps" / "example.toml"
    csv, json_text = cli_sweep(spec, tmp_path / "cli")
    seen = []
    r = hevsim.sweep(spec, client, out=tmp_path / "dask", progress=lambda done, total: seen.append((done, total)))
    assert (tmp_path / "dask" / "sweep.csv").read_bytes() == csv
    assert (tmp_path / "dask" / "sweep.json").read_bytes() == json_text
    assert r.csv.encode() == csv and len(r.rows) == 8 and all(row.ok for row in r.rows)
    assert seen[0] == (0, 8) and seen[-1] == (8, 8) and len(seen) == 9
    assert list(r.dataframe()["fuel_g"]) == [row.fuel_g for row in r.rows]


def test_refused_variant_is_a_row_with_its_error(client, tmp_path):
    spec = HERE / "sweep_errors.toml"
    csv, _ = cli_sweep(spec, tmp_path / "cli")
    r = hevsim.sweep(spec, client, progress=False)
    assert r.csv.encode() == csv
    bad = [row for row in r.rows if not row.ok]
    assert [row.variant for row in bad] == [0, 0]
    assert all("battery.toml" in row.error and "parallel_strings" in row.error for row in bad)
    assert all(row.ok for row in r.rows if row.variant > 0)


def test_bad_spec_raises_with_its_place(tmp_path):
    spec = tmp_path / "bad.toml"
    spec.write_text('vehicle = "reference-hev"\ncycles = ["nedc"]\n[variants]\n"battery.no_such_key" = [1, 2]\n')
    with pytest.raises(hevsim.DataError) as e:
        hevsim.sweep(spec)  # refused before any cluster is started
    assert e.value.file == str(spec) and e.value.line == 4 and e.value.key == "variants.battery.no_such_key"


def test_worker_killed_mid_sweep_gives_the_whole_table(tmp_path):
    spec = DATA / "sweeps" / "scaling.toml"  # 32 runs
    csv, _ = cli_sweep(spec, tmp_path / "cli")
    cluster = _cluster()
    client = Client(cluster)
    try:
        pids = client.run(os.getpid)  # worker address -> its process
        killed = {}

        def progress(done, total):
            # Once rows arrive, kill (SIGKILL) a worker that holds a task: its nanny starts a new
            # one and the scheduler runs the lost tasks again.
            if done >= 2 and not killed:
                busy = [w for w, keys in client.processing().items() if keys and w in pids]
                if busy:
                    os.kill(pids[busy[0]], signal.SIGKILL)
                    killed.update(worker=busy[0], done=done, total=total)

        r = hevsim.sweep(spec, client, progress=progress)
        assert killed, "no worker was busy to kill"
        assert killed["done"] < killed["total"]
        assert r.csv.encode() == csv
        assert pids[killed["worker"]] not in client.run(os.getpid).values()  # the process was replaced
    finally:
        client.close()
        cluster.close()


def test_command_line(tmp_path):
    # The spec as a relative path, as both commands are given it: sweep.json names it so.
    spec = os.path.relpath(DATA / "sweeps" / "example.toml", REPO)
    p = subprocess.run([executable(), "sweep", spec, "--threads", "2", "--out", str(tmp_path / "cli")], cwd=REPO,
                       capture_output=True, timeout=300)
    assert p.returncode == 0
    csv, json_text = (tmp_path / "cli" / "sweep.csv").read_bytes(), (tmp_path / "cli" / "sweep.json").read_bytes()
    env = dict(os.environ)
    p = subprocess.run([sys.executable, "-m", "hevsim.sweep", spec, "--workers", "2", "--out", str(tmp_path / "py")],
                       capture_output=True, text=True, timeout=300, env=env, cwd=REPO)
    assert p.returncode == 0, p.stderr
    assert p.stdout.encode() == csv
    assert (tmp_path / "py" / "sweep.csv").read_bytes() == csv
    assert (tmp_path / "py" / "sweep.json").read_bytes() == json_text
    assert "sweep: 8/8 runs" in p.stderr  # progress (not a terminal: a line per tenth)
    bad = tmp_path / "bad.toml"
    bad.write_text('vehicle = "reference-hev"\ncycles = ["nowhere"]\n')
    p = subprocess.run([sys.executable, "-m", "hevsim.sweep", str(bad)], capture_output=True, text=True, timeout=120,
                       env=env)
    assert p.returncode == 2 and f"{bad}:2: cycles:" in p.stderr
