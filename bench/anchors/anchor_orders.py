"""Orders in and out for the SimPy anchor (simpy_shift.py): the shift's
orders.csv read, and one row per order written in the columns
`anchors_bench paper --orders-out` writes, for compare_orders.py."""

import csv


def load_orders(path, layout):
    orders = []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            orders.append({"id": row["id"], "load": layout.index[row["load"]],
                           "unload": layout.index[row["unload"]], "release_s": float(row["release_s"])})
    orders.sort(key=lambda o: o["release_s"])
    return orders


def write_orders(path, shift, layout):
    """shift: a simpy_shift.Shift after its run."""
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["order", "agv", "release_s", "start_s", "pickup_s", "complete_s", "distance_m", "load", "unload"])
        for order, rec in zip(shift.orders, shift.records):
            cell = lambda t: "" if t is None else f"{t:.6f}"
            out.writerow([order["id"], "" if rec["agv"] is None else rec["agv"] + 1, f"{order['release_s']:.6f}",
                          cell(rec["start_s"]), cell(rec["pickup_s"]), cell(rec["complete_s"]),
                          f"{rec['distance_m']:.6f}", layout.ids[order["load"]], layout.ids[order["unload"]]])
