#!/usr/bin/env python3
"""Turns the CSV rows of scripts/mapf_vs_lacam3.py into the side-by-side Markdown table of
docs/benchmarks.md: per (map, N), each solver's first plan (time, SOC/LB) from its `first`
run, the ratios sbp/lacam3, and the sums of costs after the `anytime` runs. Figures that miss
issue 21's targets are bold: a first plan more than 5 % costlier than LaCAM3's or taking more
than half its time, a costlier result after the time limit. A count of the misses is printed
last.

Usage: scripts/lacam3_table.py runs.csv [more.csv ...]
"""

import csv
import sys


def fnum(x):
    try:
        v = float(x)
    except (TypeError, ValueError):
        return None
    return None if v != v else v


def ms(t):
    return f"{t:.0f} ms" if t >= 100 else f"{t:.1f} ms"


def main():
    rows = []
    for path in sys.argv[1:]:
        with open(path) as f:
            rows.extend(csv.DictReader(f))
    keys = []
    by = {}
    for r in rows:
        k = (r["map"], r["scen"], int(r["agents"]))
        if k not in by:
            keys.append(k)
            by[k] = {}
        by[k][(r["solver"], r["mode"])] = r
    print("| map | scen | N | LB | lacam3 first: ms · SOC/LB | sbp first: ms · SOC/LB "
          "| first SOC sbp/lacam3 · time sbp/lacam3 | lacam3 10 s SOC/LB | sbp 10 s SOC/LB "
          "| 10 s SOC sbp/lacam3 |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    misses = 0
    for k in keys:
        d = by[k]
        lb = int(d[next(iter(d))]["soc_lb"])

        def first(solver):
            r = d.get((solver, "first"))
            if not r or r["solved"] != "True":
                return None
            return fnum(r["first_time_ms"]), int(r["first_soc"])

        def final(solver):
            r = d.get((solver, "anytime"))
            if not r or r["solved"] != "True":
                return None
            return int(r["soc"])

        lf, sf = first("lacam3"), first("sbp")
        la, sa = final("lacam3"), final("sbp")
        cell = lambda f: f"{ms(f[0])} · {f[1] / lb:.2f}" if f else "none"
        if lf and sf:
            c, t = sf[1] / lf[1], sf[0] / lf[0]
            miss = c > 1.05 or t > 0.5
            misses += miss
            ratio = f"{c:.2f} · {t:.2g}"
            ratio = f"**{ratio}**" if miss else ratio
        else:
            ratio = "–"
        if la and sa:
            c = sa / la
            misses += c > 1
            end = f"**{c:.3f}**" if c > 1 else f"{c:.3f}"
        else:
            end = "–"
        scen = k[1].rsplit("-", 1)[-1].removesuffix(".scen")
        lacam_end = f"{la / lb:.2f}" if la else "none"
        sbp_end = f"{sa / lb:.3f}" if sa else "none"
        print(f"| {k[0]} | {scen} | {k[2]} | {lb} | {cell(lf)} | {cell(sf)} | {ratio} "
              f"| {lacam_end} | {sbp_end} | {end} |")
    print(f"\n{misses} figures miss the targets.")


if __name__ == "__main__":
    main()
