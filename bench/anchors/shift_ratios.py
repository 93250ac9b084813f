#!/usr/bin/env python3
"""The shift anchor's table and ratios, from the JSON lines of alternated runs
(bench/run_anchors.sh): simpy.jsonl, agvsim_shortest.jsonl, agvsim_dstar.jsonl
in one folder, one line per run.

A ratio is printed only for runs that did the same work: otherwise a faster
side may simply have done less. Per shift (CPU time of the whole shift) the
moves, metres and orders done must agree within WORK_TOLERANCE; per move
(CPU time over node moves, which scales out how many moves were made, not
what kind) the orders done within WORK_TOLERANCE and the moves within
PER_MOVE_TOLERANCE. Refused ratios say which figure differs and by how much.
"""

import json
import os
import statistics
import sys

WORK_TOLERANCE = 0.01
PER_MOVE_TOLERANCE = 0.05


def load_runs(path):
    with open(path) as f:
        runs = [json.loads(line) for line in f if line.strip()]
    # A deterministic shift does the same work every run; only the times vary.
    for field in ("moves", "distance_m", "orders_done"):
        if len({r[field] for r in runs}) != 1:
            sys.exit(f"{path}: {field} differs between runs of the same shift")
    return runs


def summary(runs):
    first = runs[0]
    cpu_s = statistics.median(r["cpu_s"] for r in runs)
    return {"label": first["side"] if first["side"] == "simpy" else f"agvsim {first['policy']}",
            "moves": first["moves"], "distance_m": first["distance_m"], "orders_done": first["orders_done"],
            "events": first["events"], "cpu_s": cpu_s, "cpu_min_s": min(r["cpu_s"] for r in runs),
            "cpu_max_s": max(r["cpu_s"] for r in runs), "us_per_move": 1e6 * cpu_s / first["moves"],
            "runs": len(runs)}


def differences(ours, anchor):
    return {field: ours[field] / anchor[field] - 1.0 for field in ("moves", "distance_m", "orders_done")}


def main():
    folder = sys.argv[1]
    simpy = summary(load_runs(os.path.join(folder, "simpy.jsonl")))
    sides = [summary(load_runs(os.path.join(folder, name)))
             for name in ("agvsim_shortest.jsonl", "agvsim_dstar.jsonl")]
    print(f"shift (paper map, orders.csv, 30 AGVs, 8 h), CPU time: median of {simpy['runs']} alternated runs")
    print(f"  {'side':<20}{'moves':>8}{'km':>9}{'done':>6}{'events':>9}{'cpu s':>8}{'(min-max)':>16}{'us/move':>9}")
    for r in [simpy] + sides:
        print(f"  {r['label']:<20}{r['moves']:>8}{r['distance_m'] / 1000:>9.2f}{r['orders_done']:>6}{r['events']:>9}"
              f"{r['cpu_s']:>8.3f}{'(' + format(r['cpu_min_s'], '.3f') + '-' + format(r['cpu_max_s'], '.3f') + ')':>16}"
              f"{r['us_per_move']:>9.2f}")
    print(f"  work against SimPy's (tolerance: {WORK_TOLERANCE:.0%} per shift; per move, moves {PER_MOVE_TOLERANCE:.0%})")
    for r in sides:
        d = differences(r, simpy)
        print(f"    {r['label']}: moves {d['moves']:+.2%}, metres {d['distance_m']:+.2%}, "
              f"orders done {d['orders_done']:+.2%}")
    for r in sides:
        d = differences(r, simpy)
        off = [f"{k} {v:+.2%}" for k, v in d.items() if abs(v) > WORK_TOLERANCE]
        if off:
            print(f"  ratio {r['label']} / SimPy per shift: not printed, the work differs ({', '.join(off)})")
        else:
            print(f"  ratio {r['label']} / SimPy per shift: x{simpy['cpu_s'] / r['cpu_s']:.1f} (CPU time)")
        off = [f"{k} {d[k]:+.2%}" for k, limit in (("orders_done", WORK_TOLERANCE), ("moves", PER_MOVE_TOLERANCE))
               if abs(d[k]) > limit]
        if off:
            print(f"  ratio {r['label']} / SimPy per move: not printed, the work differs ({', '.join(off)})")
        else:
            print(f"  ratio {r['label']} / SimPy per move: x{simpy['us_per_move'] / r['us_per_move']:.1f} "
                  f"(CPU per move)")


if __name__ == "__main__":
    main()
