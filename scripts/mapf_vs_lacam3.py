#!/usr/bin/env python3
"""Runs `sbp mapf` and LaCAM3 side by side on the same (map, scenario, N) instances and writes
one CSV row per run (series, solver, mode, map, scen, agents, solved, soc, soc_lb, time_ms,
wall_ms, first_time_ms, first_soc); `sbp batch mapf --plot-cost F --external CSV` reads the
series, agents, soc and soc_lb columns.

Usage:
  scripts/mapf_vs_lacam3.py --sbp target/release/sbp --lacam3 /path/to/lacam3/main \
      --maps data/maps --scens 1 --agents 50,100,200,400 --time-limit 10 \
      --modes first,anytime --out runs.csv

Modes: `first` = sbp `--refine none` against lacam3 `--no-star`; `anytime` = sbp (LNS,
the default) against lacam3's default anytime search. Both solvers get the same cores: sbp's
rayon pool has one thread per core (`RAYON_NUM_THREADS`), lacam3 runs with its defaults
(multi-threaded: 10 PIBT threads, 4 refiners); `--single-thread` runs both on one thread
(`RAYON_NUM_THREADS=1`, lacam3 `--no-multi-thread`). `--scen-kind seeded` reads
`scen/NAME-seeded-K.scen` (the large maps' scenarios from scripts/gen_scen.py). LaCAM3 is not part of this repository: build it
from github.com/Kei18/lacam3 beside it. Nothing here is LaCAM3 code.
"""

import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile
import time


def scen_agents(path):
    with open(path) as f:
        return sum(1 for line in f if line.strip() and not line.startswith("version"))


SINGLE = False


def run_lacam3(exe, mp, scen, n, limit, mode):
    with tempfile.NamedTemporaryFile(suffix=".txt", delete=False) as tmp:
        out = tmp.name
    cmd = [exe, "-m", mp, "-i", scen, "-N", str(n), "-t", str(int(limit)), "-o", out, "-l"]
    if mode == "first":
        cmd.append("--no-star")
    if SINGLE:
        cmd.append("--no-multi-thread")
    t0 = time.monotonic()
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=limit * 3 + 30)
    wall = (time.monotonic() - t0) * 1000
    kv = {}
    with open(out) as f:
        for line in f:
            if "=" in line:
                k, v = line.strip().split("=", 1)
                kv[k] = v
    os.unlink(out)
    solved = kv.get("solved") == "1"
    first_t = float(kv.get("comp_time_initial_solution", "nan"))
    return {
        "solved": solved,
        "soc": int(kv["soc"]) if solved else "",
        "soc_lb": int(kv["soc_lb"]),
        "time_ms": float(kv["comp_time"]),
        "wall_ms": round(wall, 1),
        "first_time_ms": first_t if mode == "anytime" else float(kv["comp_time"]),
        "first_soc": int(kv["soc"]) if (solved and mode == "first") else "",
    }


def run_sbp(exe, mp, scen, n, limit, mode):
    cmd = [exe, "mapf", mp, "--scen", scen, "--agents", str(n), "--time-limit", str(limit),
           "--format", "json"]
    if mode == "first":
        cmd += ["--refine", "none"]
    t0 = time.monotonic()
    env = dict(os.environ)
    if SINGLE:
        env["RAYON_NUM_THREADS"] = "1"
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=limit * 3 + 30, env=env)
    wall = (time.monotonic() - t0) * 1000
    r = json.loads(p.stdout)
    solved = r["status"] == "solved"
    return {
        "solved": solved,
        "soc": r["soc"] if solved else "",
        "soc_lb": r["soc_lb"],
        "time_ms": r["stats"]["time_ms"],
        "wall_ms": round(wall, 1),
        "first_time_ms": r["first"]["time_ms"] if r["first"] else "",
        "first_soc": r["first"]["soc"] if r["first"] else "",
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sbp", required=True)
    ap.add_argument("--lacam3", required=True)
    ap.add_argument("--maps", default="data/maps")
    ap.add_argument("--map", action="append", help="map names (default: every .map)")
    ap.add_argument("--scens", default="1", help="scenario numbers, e.g. 1,2,3")
    ap.add_argument("--agents", default="50,100,200,400")
    ap.add_argument("--time-limit", type=float, default=10)
    ap.add_argument("--modes", default="first,anytime")
    ap.add_argument("--scen-kind", default="random", help="random (MovingAI) or seeded")
    ap.add_argument("--single-thread", action="store_true")
    ap.add_argument("--out", required=True)
    ap.add_argument("--append", action="store_true", help="add rows to an existing --out")
    a = ap.parse_args()
    global SINGLE
    SINGLE = a.single_thread
    names = a.map or sorted(f[:-4] for f in os.listdir(a.maps) if f.endswith(".map"))
    fields = ["series", "solver", "mode", "map", "scen", "agents", "solved", "soc", "soc_lb", "time_ms",
              "wall_ms", "first_time_ms", "first_soc"]
    with open(a.out, "a" if a.append else "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        if not a.append:
            w.writeheader()
        for name in names:
            mp = os.path.join(a.maps, name + ".map")
            for k in a.scens.split(","):
                scen = os.path.join(a.maps, "scen", f"{name}-{a.scen_kind}-{k}.scen")
                if not os.path.exists(scen):
                    continue
                for n in map(int, a.agents.split(",")):
                    if n > scen_agents(scen):
                        continue
                    for mode in a.modes.split(","):
                        for solver, fn, exe in [("lacam3", run_lacam3, a.lacam3),
                                                ("sbp", run_sbp, a.sbp)]:
                            row = fn(exe, mp, scen, n, a.time_limit, mode)
                            label = "first" if mode == "first" else f"{a.time_limit:g} s"
                            row.update(series=f"{solver} {label}", solver=solver, mode=mode, map=name,
                                       scen=os.path.basename(scen), agents=n)
                            w.writerow(row)
                            f.flush()
                            print(row, file=sys.stderr)


if __name__ == "__main__":
    main()
