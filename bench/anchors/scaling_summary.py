#!/usr/bin/env python3
"""The scaling series' figures (bench/run_anchors.sh --scaling), from
bench/scaling.csv: per fleet size the CPU time, peak memory, share of orders
served, gridlocks, CPU per event and events per order; then the growth
exponents of CPU time and peak memory, fitted by least squares on log-log
over all sizes and between neighbouring sizes.
"""

import csv
import math
import sys


def slope(xs, ys):
    lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    var = sum((x - mx) ** 2 for x in lx)
    return sum((x - mx) * (y - my) for x, y in zip(lx, ly)) / var if var > 0 else float("nan")


def main():
    with open(sys.argv[1], newline="") as f:
        rows = sorted(csv.DictReader(f), key=lambda r: int(r["agvs"]))
    print("scaling (grid_warehouse_for_fleet(n), 35 orders per AGV, 8 h, dstar-lite)")
    print(f"  {'agvs':>6}{'cpu s':>9}{'peak MB':>9}{'served':>8}{'gridlocks':>10}{'us/event':>9}{'events/order':>13}")
    for r in rows:
        events, done, orders = int(r["events"]), int(r["orders_done"]), int(r["orders"])
        cpu_s = float(r["cpu_s"])
        print(f"  {int(r['agvs']):>6}{cpu_s:>9.2f}{float(r['peak_rss_mb']):>9.0f}{done / orders:>8.1%}"
              f"{int(r['gridlocks']):>10}{1e6 * cpu_s / events:>9.2f}{events / max(done, 1):>13.0f}")
    if len(rows) < 2:
        return
    agvs = [int(r["agvs"]) for r in rows]
    cpu = [max(float(r["cpu_s"]), 1e-6) for r in rows]
    rss = [float(r["peak_rss_mb"]) for r in rows]
    print(f"  growth exponent over {agvs[0]}..{agvs[-1]} AGVs: CPU time n^{slope(agvs, cpu):.2f}, "
          f"peak memory n^{slope(agvs, rss):.2f}")
    steps = ", ".join(f"{a}->{b}: n^{slope([a, b], [c, d]):.2f}"
                      for a, b, c, d in zip(agvs, agvs[1:], cpu, cpu[1:]))
    print(f"  CPU time between sizes: {steps}")


if __name__ == "__main__":
    main()
