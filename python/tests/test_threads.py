"""Runs release the GIL: two threads running cycles at once give the results of one thread, and
Python code keeps running while a run steps."""
import threading
import time

import numpy as np

import hevsim


def _run(car, cycle, out, i):
    out[i] = hevsim.run_cycle(car, cycle, soc_start=0.55)


def test_two_threads_give_the_results_of_one():
    car = hevsim.load_vehicle("reference-hev")
    alone = {c: hevsim.run_cycle(car, c, soc_start=0.55) for c in ("nedc", "ftp75")}
    out = [None] * 4
    threads = [threading.Thread(target=_run, args=(car, c, out, i))
               for i, c in enumerate(["nedc", "ftp75", "nedc", "ftp75"])]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i, c in enumerate(["nedc", "ftp75", "nedc", "ftp75"]):
        assert out[i].summary == alone[c].summary
        assert out[i].series.keys() == alone[c].series.keys()
        for k in alone[c].series:
            np.testing.assert_array_equal(out[i].series[k], alone[c].series[k])


def test_the_gil_is_released_while_a_run_steps():
    # A run long enough to see (WLTC at a 1 ms step: about a second); the main thread ticks
    # meanwhile. With the GIL held through the run, the main thread would stall for all of it.
    car = hevsim.load_vehicle("reference-hev")
    t0 = time.perf_counter()
    hevsim.run_cycle(car, "wltc3b", dt_s=0.001, record=False)
    run_s = time.perf_counter() - t0
    th = threading.Thread(target=hevsim.run_cycle, args=(car, "wltc3b"), kwargs={"dt_s": 0.001, "record": False})
    ticks = []
    th.start()
    while th.is_alive():
        ticks.append(time.perf_counter())
        time.sleep(0.001)
    th.join()
    gaps = np.diff(ticks)
    assert len(ticks) > 10
    assert gaps.max() < 0.5 * run_s, f"the main thread stalled {gaps.max():.3f} s of a {run_s:.3f} s run"
