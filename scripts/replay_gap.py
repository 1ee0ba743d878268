#!/usr/bin/env python3
"""The battery energy the replay of the DP's decisions draws beyond the DP's own, per stage and by cause.

usage: scripts/replay_gap.py DIR [--speed-step-rpm 400]
  DIR: the folder of `hevsim optimal VEHICLE CYCLE --replay --out DIR` (trajectory.csv, the DP's
  stages; replay_timeseries.csv, the forward run's every step). Writes DIR/gap_per_stage.csv.

Per DP stage [t, t + dt): the forward run's battery terminal energy over the stage less the DP's
(its terminal power times dt), kJ, > 0 where the forward model drew more. The stage's cause, in
this order: the forward engine stopping or cranking at some step of the stage; the DP's engine
fuelled and the forward one running throughout (lock-up, or power split, the latter split into
"engine speed steps", the DP's engine speed changing by more than --speed-step-rpm to the stage
before or after, and "steady"); the DP's engine off and the forward one at rest throughout (at
rest; in the DP's mode clutch; in the other clutch); the rest.
"""
import argparse
import sys

import numpy as np
import pandas as pd


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir")
    ap.add_argument("--speed-step-rpm", type=float, default=400.0)
    a = ap.parse_args()
    tr = pd.read_csv(f"{a.dir}/trajectory.csv")
    ts = pd.read_csv(f"{a.dir}/replay_timeseries.csv")
    dt = float(ts.time_s.iloc[1] - ts.time_s.iloc[0])
    start = ts.time_s.values - dt  # a step's sample is at its end
    step = np.maximum(tr.engine_speed_rpm.diff().abs().fillna(0), tr.engine_speed_rpm.diff(-1).abs().fillna(0))
    rows = []
    for k, p in tr.iterrows():
        m = (start >= p.time_s - 1e-9) & (start < p.time_s + p.dt_s - 1e-9)
        if not m.any():
            continue
        gap = ts.battery_power_w.values[m].sum() * dt / 1e3 - p.battery_power_kw * p.dt_s
        st = ts.engine_state.values[m]  # 0 off, 1 cranking, 2 running, 3 stopping
        clutch = ts.transmission_mode.values[m] - 1  # 0 mode 1, 1 mode 2, 2 lock-up
        mode = int(p["mode"])  # 0 electric 1, 1 electric 2, 2 hybrid 1, 3 hybrid 2, 4 lock-up
        dp_clutch = {0: 0, 2: 0, 1: 1, 3: 1, 4: 2}[mode]
        if (st == 3).any():
            cause = "engine stopping"
        elif (st == 1).any():
            cause = "cranking"
        elif p.fuel_on == 1 and (st == 2).all():
            if mode == 4:
                cause = "lock-up, engine running"
            elif step[k] > a.speed_step_rpm:
                cause = "power split, engine speed steps"
            else:
                cause = "power split, steady"
        elif p.fuel_on == 0 and (st == 0).all():
            if p.speed_kmh == 0 and p.accel_m_s2 == 0:
                cause = "electric, at rest"
            elif (clutch == dp_clutch).all():
                cause = "electric, the DP's clutch"
            else:
                cause = "electric, the other clutch"
        else:
            cause = "other"
        rows.append((p.time_s, cause, gap))
    df = pd.DataFrame(rows, columns=["time_s", "cause", "gap_kj"])
    df.to_csv(f"{a.dir}/gap_per_stage.csv", index=False)
    g = df.groupby("cause").gap_kj.agg(["sum", "count"]).sort_values("sum", ascending=False)
    g.columns = ["gap_kj", "stages"]
    print(g.round(1).to_string())
    print(f"total {df.gap_kj.sum():.1f} kJ")
    return 0


if __name__ == "__main__":
    sys.exit(main())
