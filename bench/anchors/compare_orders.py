#!/usr/bin/env python3
"""Order by order, where the SimPy anchor and agvsim part ways.

    anchors_bench paper --policy shortest --orders-out /tmp/agvsim.csv
    python3 bench/anchors/simpy_shift.py --orders-out /tmp/simpy.csv
    python3 bench/anchors/compare_orders.py /tmp/agvsim.csv /tmp/simpy.csv

Prints how many orders went to the same AGV and ended at the same instant
(to 1 ms), the first order that did not (the place to look for a rule the
two models do not share), and the totals of both.
"""

import argparse
import csv


def read(path):
    with open(path, newline="") as f:
        return {row["order"]: row for row in csv.DictReader(f)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("agvsim_csv")
    parser.add_argument("simpy_csv")
    args = parser.parse_args()
    ours, theirs = read(args.agvsim_csv), read(args.simpy_csv)
    same_agv = identical = 0
    first = None
    for order, a in sorted(ours.items(), key=lambda kv: float(kv[1]["release_s"])):
        b = theirs.get(order)
        if b is None:
            continue
        same_agv += a["agv"] == b["agv"]
        ends_alike = (a["complete_s"] == b["complete_s"] == "" or
                      (a["complete_s"] and b["complete_s"] and
                       abs(float(a["complete_s"]) - float(b["complete_s"])) < 1e-3))
        if a["agv"] == b["agv"] and ends_alike:
            identical += 1
        elif first is None:
            first = (order, a, b)
    print(f"orders: {len(ours)} agvsim, {len(theirs)} SimPy; same AGV {same_agv}, "
          f"same AGV and end {identical}")
    if first:
        order, a, b = first
        print(f"first to differ: {order} released at {float(a['release_s']):.1f} s")
        for side, row in (("agvsim", a), ("SimPy", b)):
            print(f"  {side:<7} AGV {row['agv'] or '-'}, start {row['start_s'] or '-'}, pickup {row['pickup_s'] or '-'}, "
                  f"complete {row['complete_s'] or '-'}, {float(row['distance_m']):.2f} m")
    for side, rows in (("agvsim", ours), ("SimPy", theirs)):
        done = sum(1 for r in rows.values() if r["complete_s"])
        metres = sum(float(r["distance_m"]) for r in rows.values())
        print(f"{side}: {done} done, {metres / 1000:.2f} km driven with an order")


if __name__ == "__main__":
    main()
