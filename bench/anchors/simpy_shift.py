#!/usr/bin/env python3
"""The paper warehouse's 8-hour shift written in SimPy: the anchor that
bench/run_anchors.sh compares agvsim's engine with (bench/RESULTS.md, Anchors).

Same inputs as `anchors_bench paper`: data/paper/nodes.csv, edges.csv and
orders.csv (980 orders), 30 AGVs starting at the first 30 park spots in id
order, fifo-nearest dispatch, loading and unloading 10 s, cruise speed
1 m/s (or the edge's limit), an 8-hour shift.

Rules kept from the engine (docs/engine.md, docs/shifts.md):
- a node holds one AGV: one simpy.Resource(capacity=1) per node. An AGV
  requests its next node before leaving and releases the node it left once
  it is following_gap_m (1 m) along the edge, as the engine's clearance does;
- routes are shortest by length, from a reverse Dijkstra per target node,
  computed once and cached (next hop and distance for every node), like the
  engine's distance cache; fifo-nearest uses the same distances;
- orders are released at release_s into the waiting pool; a dispatch round
  runs at every release and whenever an AGV becomes free: in pool order each
  order goes to the free AGV with the shortest route to its pickup;
- an idle AGV drives home (IdleRule home) and is free on the way: it looks
  for an order at every node it reaches, as the engine's returning AGVs do.

Simplifications (why the figures are an anchor, not a replica):
- no turning on the spot (the engine turns at 1 rad/s), no energy model,
  no batteries, no rack stock (anchors_bench paper turns stock off too);
- one-lane two-way aisles are not locked for one direction: only the node
  resources keep AGVs apart;
- no D* Lite and no back-off resolver: a request not granted within 5 s
  (the engine's gridlock retry) is withdrawn; when the wait closes a
  wait-for cycle (the holder waits, through others, for this AGV) the AGV
  takes a route that avoids the node it waited for (a plain Dijkstra, not
  cached) or, with none, steps to any free neighbour and routes from there;
  otherwise it asks again. Without this the head-on waits at the door spurs
  of the one-way south corridor stop the shift within the first hour;
- the pool is a list rather than a simpy.Store, because fifo-nearest picks
  the AGV for an order, while a Store hands items to whoever asked first.

Events counted: every SimPy event an AGV or the release process yields
(each timeout, each node request, each wait for an order), i.e. what the
simulation schedules on SimPy's heap; SimPy's own internal events
(process initialisation, request releases) are not counted.

Prints one JSON line: events, orders done, wall and CPU time, events per second of each.
"""

import argparse
import csv
import heapq
import json
import os
import time

import simpy

LOAD_S = 10.0
UNLOAD_S = 10.0
CRUISE_MPS = 1.0
FOLLOWING_GAP_M = 1.0
RETRY_S = 5.0
AGV_COUNT = 30
SHIFT_S = 8 * 3600.0


class Layout:
    def __init__(self, folder):
        self.ids = []
        self.index = {}
        self.kind = []
        with open(os.path.join(folder, "nodes.csv"), newline="") as f:
            for row in csv.DictReader(f):
                self.index[row["id"]] = len(self.ids)
                self.ids.append(row["id"])
                self.kind.append(row["kind"])
        n = len(self.ids)
        # out_arcs[u] = [(v, seconds)], in_arcs[v] = [(u, seconds)].
        self.out_arcs = [[] for _ in range(n)]
        self.in_arcs = [[] for _ in range(n)]
        with open(os.path.join(folder, "edges.csv"), newline="") as f:
            for row in csv.DictReader(f):
                u, v = self.index[row["from"]], self.index[row["to"]]
                length = float(row["length_m"])
                speed = min(CRUISE_MPS, float(row["max_speed_mps"])) if row["max_speed_mps"] else CRUISE_MPS
                seconds = length / speed
                self.add_arc(u, v, seconds, length)
                if row["direction"] == "both":
                    self.add_arc(v, u, seconds, length)
        self.parks = sorted((i for i in range(n) if self.kind[i] == "park"), key=lambda i: self.ids[i])
        self._fields = {}

    def add_arc(self, u, v, seconds, length):
        self.out_arcs[u].append((v, seconds, length))
        self.in_arcs[v].append((u, seconds, length))

    def field(self, target):
        """(distance to target, next hop) for every node; one reverse Dijkstra per target, cached."""
        cached = self._fields.get(target)
        if cached is not None:
            return cached
        n = len(self.ids)
        dist = [float("inf")] * n
        next_hop = [-1] * n
        dist[target] = 0.0
        heap = [(0.0, target)]
        while heap:
            d, v = heapq.heappop(heap)
            if d > dist[v]:
                continue
            for u, _, length in self.in_arcs[v]:
                nd = d + length
                if nd < dist[u]:
                    dist[u] = nd
                    next_hop[u] = v
                    heapq.heappush(heap, (nd, u))
        self._fields[target] = (dist, next_hop)
        return dist, next_hop

    def route(self, start, target):
        _, next_hop = self.field(target)
        path = []
        node = start
        while node != target:
            node = next_hop[node]
            if node < 0:
                raise ValueError(f"no route {self.ids[start]} -> {self.ids[target]}")
            path.append(node)
        return path

    def route_avoiding(self, start, target, avoid):
        """Shortest route that does not enter `avoid` (a detour after a refused request); None if none."""
        n = len(self.ids)
        dist = [float("inf")] * n
        prev = [-1] * n
        dist[start] = 0.0
        heap = [(0.0, start)]
        while heap:
            d, u = heapq.heappop(heap)
            if u == target:
                break
            if d > dist[u]:
                continue
            for v, _, length in self.out_arcs[u]:
                if v == avoid:
                    continue
                nd = d + length
                if nd < dist[v]:
                    dist[v] = nd
                    prev[v] = u
                    heapq.heappush(heap, (nd, v))
        if dist[target] == float("inf"):
            return None
        path = []
        node = target
        while node != start:
            path.append(node)
            node = prev[node]
        path.reverse()
        return path


class Shift:
    def __init__(self, env, layout, orders, agv_count):
        self.env = env
        self.layout = layout
        self.orders = orders
        self.nodes = [simpy.Resource(env, capacity=1) for _ in layout.ids]
        self.pool = []          # released, not yet dispatched, in release order
        self.free = {}          # agv -> the event that wakes it with an order
        self.position = [0] * agv_count
        self.events = 0
        self.done = 0
        self.travel = {}        # (u, v) -> seconds
        for u, arcs in enumerate(layout.out_arcs):
            for v, seconds, _ in arcs:
                self.travel[(u, v)] = seconds
        self.homes = layout.parks[:agv_count]
        self.hold = {}          # agv -> its granted request on the node it stands on
        self.holder = {}        # node -> the agv holding it
        self.waiting_for = {}   # agv -> the node it has requested and waits for
        for agv, home in enumerate(self.homes):
            self.position[agv] = home
        env.process(self.release_orders())
        for agv in range(agv_count):
            env.process(self.agv(agv))

    def count(self, event):
        self.events += 1
        return event

    def release_orders(self):
        for order in self.orders:
            if order["release_s"] > self.env.now:
                yield self.count(self.env.timeout(order["release_s"] - self.env.now))
            self.pool.append(order)
            self.dispatch()

    def dispatch(self):
        # fifo-nearest: in pool order, each order to the free AGV nearest its pickup.
        while self.pool and self.free:
            order = self.pool.pop(0)
            dist, _ = self.layout.field(order["load"])
            agv = min(self.free, key=lambda a: (dist[self.position[a]], a))
            self.free.pop(agv).succeed(order)

    def make_free(self, agv):
        wake = self.env.event()
        self.free[agv] = wake
        self.dispatch()
        return wake

    def drive(self, agv, target, wake=None):
        """Node by node to target; returns early (False) when `wake` fires on the way."""
        layout = self.layout
        path = layout.route(self.position[agv], target)
        held = self.hold[agv]
        while path:
            if wake is not None and wake.triggered:
                return False
            here = self.position[agv]
            nxt = path[0]
            request = self.count(self.nodes[nxt].request())
            if request.triggered:  # granted at once: no patience timer to schedule
                yield request
            else:
                patience = self.count(self.env.timeout(RETRY_S))
                self.waiting_for[agv] = nxt
                yield request | patience
                del self.waiting_for[agv]
                if not request.triggered:
                    request.cancel()
                    path = self.way_out(agv, here, nxt, target) or path
                    continue
            self.holder[nxt] = agv
            seconds = self.travel[(here, nxt)]
            length = seconds * CRUISE_MPS
            gap_s = min(seconds, FOLLOWING_GAP_M / CRUISE_MPS) if length > 0 else 0.0
            # The node behind is released once the AGV is the following gap away.
            yield self.count(self.env.timeout(gap_s))
            self.nodes[here].release(held)
            del self.holder[here]
            yield self.count(self.env.timeout(seconds - gap_s))
            held = request
            self.hold[agv] = held
            self.position[agv] = nxt
            path.pop(0)
        return True

    def in_wait_cycle(self, agv, node):
        """True when the holder of `node` waits, through a chain of waits, for this AGV."""
        seen = set()
        other = self.holder.get(node)
        while other is not None and other not in seen:
            if other == agv:
                return True
            seen.add(other)
            wanted = self.waiting_for.get(other)
            if wanted is None:
                return False
            other = self.holder.get(wanted)
        return False

    def way_out(self, agv, here, blocked, target):
        """After RETRY_S without `blocked`: a new path if the wait is a deadlock, else None (ask again).

        The engine's D* Lite plans around the cycle and its resolver backs an
        AGV off; here: a route that avoids the blocked node, or failing that a
        step to any free neighbour and a fresh route from there."""
        if not self.in_wait_cycle(agv, blocked):
            return None
        layout = self.layout
        detour = layout.route_avoiding(here, target, blocked)
        if detour is not None:
            return detour
        for v, _, _ in layout.out_arcs[here]:
            if v != blocked and self.nodes[v].count == 0 and not self.nodes[v].queue:
                return [v] + (layout.route(v, target) if v != target else [])
        return None

    def agv(self, agv):
        home = self.homes[agv]
        first = self.nodes[home].request()
        self.hold[agv] = first
        self.holder[home] = agv
        yield self.count(first)
        while True:
            wake = self.make_free(agv)
            if self.position[agv] != home:
                yield from self.drive(agv, home, wake)
            if not wake.triggered:
                yield self.count(wake)
            order = wake.value
            yield from self.drive(agv, order["load"])
            yield self.count(self.env.timeout(LOAD_S))
            yield from self.drive(agv, order["unload"])
            yield self.count(self.env.timeout(UNLOAD_S))
            self.done += 1


def load_orders(path, layout):
    orders = []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            orders.append({"id": row["id"], "load": layout.index[row["load"]],
                           "unload": layout.index[row["unload"]], "release_s": float(row["release_s"])})
    orders.sort(key=lambda o: o["release_s"])
    return orders


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--layout", default=os.path.join(here, "..", "..", "data", "paper"))
    parser.add_argument("--orders", default=None, help="default: LAYOUT/orders.csv")
    parser.add_argument("--agvs", type=int, default=AGV_COUNT)
    parser.add_argument("--hours", type=float, default=SHIFT_S / 3600.0)
    args = parser.parse_args()

    start = time.perf_counter()
    cpu_start = time.process_time()
    layout = Layout(args.layout)
    orders = load_orders(args.orders or os.path.join(args.layout, "orders.csv"), layout)
    env = simpy.Environment()
    shift = Shift(env, layout, orders, args.agvs)
    env.run(until=args.hours * 3600.0)
    wall_s = time.perf_counter() - start
    # CPU time too: the machine is shared, and wall time counts the waits for a core.
    cpu_s = time.process_time() - cpu_start
    print(json.dumps({"side": "simpy", "case": "paper-orders-csv", "simpy": simpy.__version__,
                      "agvs": args.agvs, "nodes": len(layout.ids), "orders": len(orders),
                      "orders_done": shift.done, "events": shift.events, "wall_s": round(wall_s, 4),
                      "cpu_s": round(cpu_s, 4), "events_per_s": round(shift.events / wall_s),
                      "events_per_cpu_s": round(shift.events / cpu_s)}))


if __name__ == "__main__":
    main()
