#!/usr/bin/env python3
"""The paper warehouse's 8-hour shift written in SimPy: the anchor that
bench/run_anchors.sh compares agvsim's engine with (bench/RESULTS.md, Anchors).

Same inputs as `anchors_bench paper`: data/paper/nodes.csv, edges.csv and
orders.csv (980 orders), 30 AGVs at the first 30 park spots in id order, an
8-hour shift. Same rules as the engine with `--policy shortest`, written again
from docs/engine.md, docs/shifts.md and core/ (not replayed from a trace), so
that both make the same moves; run_anchors.sh compares the moves, metres
and orders done of the two before it prints a ratio. On the paper shift
they agree exactly: 77,455 moves, 169,939.5 m, 975 orders done, 272
deadlocks, every order served by the same AGV and done at the same instant
(compare_orders.py).

- Motion: 1 m/s (or the edge's limit); a turn on the spot at 1 rad/s before
  an edge; an edge more than 135 degrees behind the heading driven in reverse
  without turning; loading and unloading 10 s; AGVs start facing out of
  their park spur.
- A node holds one AGV: the next node is taken when the move starts (before
  the turn), the one left is released once the AGV is 1 m along the edge,
  ahead of anything else due at that instant (UrgentTimeout).
  A refused AGV waits until the node it wanted is released, then decides
  again (nothing polls). An AGV bound for a bay (door, park spot: a one-node
  cul-de-sac) does not drive onto its mouth while another AGV is in the bay.
- Routes: the `shortest` policy's turn-aware A* (1 m per radian turned),
  planned when a leg starts and again only when the AGV is off its route.
- Dispatch, fifo-nearest: a round whenever an order is released, an AGV
  becomes free or an order's bay finishes a service; in release order each
  order goes to the free AGV with the shortest route to its pickup (ties to
  the lower index), offered only while its bays have fewer than 4 AGVs bound
  for them. Free: no order, not backing off, standing at a node (parked,
  halted or waiting). An AGV on its way home stops at each node it reaches
  while orders wait, so the round can use it.
- Deadlocks: a wait that closes a wait-for cycle of waiting AGVs goes to the
  resolver (anchor_resolver.py: the engine's back-off to a refuge), the AGV
  backed off stays at its refuge until the others drove past (60 s at most).

Left out, as the benchmark's shift does not use them: energy, batteries,
chargers, rack stock (anchors_bench paper turns it off), breakdowns, traffic
zones, one-way locking of one-lane aisles (a node holds one AGV, so on the
paper layout, whose aisles are single edges, it never refuses a move), idle
AGVs nudged out of the way (they rest in their own park spurs) and the
watchdog. anchor_resolver.py names what it leaves out. With other inputs
the two models may part; compare_orders.py shows where.

Timed, as anchors_bench times the engine, from the loaded inputs to the
shift's end. Events counted: every SimPy event an AGV or the order release
yields. A move is an arrival at a node; metres include the part of a move
the shift's end cuts off, as the engine books it.

Prints one JSON line: moves, metres, orders done, events, wall and CPU time.
"""

import argparse
import json
import math
import os
import sys
import time

import simpy

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from anchor_layout import Layout, turn_angle_rad  # noqa: E402
from anchor_orders import load_orders, write_orders  # noqa: E402
from anchor_resolver import BackOffs, Resolver  # noqa: E402

LOAD_S = 10.0
UNLOAD_S = 10.0
CRUISE_MPS = 1.0
TURN_RADPS = 1.0
FOLLOWING_GAP_M = 1.0
HALT_S = 1.0
MAX_AGVS_PER_BAY = 4
BACK_OFF_PATIENCE_S = 30.0
YIELD_MAX_S = 60.0
AGV_COUNT = 30
SHIFT_S = 8 * 3600.0
BACKWARD_RAD = 3 * math.pi / 4


class UrgentTimeout(simpy.events.Event):
    """simpy.Timeout at URGENT priority: at one instant a node is cleared before
    anybody arrives, so an AGV arriving then sees it free, as the engine orders
    its events (docs/engine.md, "Time"). Written as SimPy writes Timeout."""

    def __init__(self, env, delay):
        super().__init__(env)
        self._ok, self._value = True, None
        env.schedule(self, simpy.core.URGENT, delay)


class Shift(BackOffs):
    def __init__(self, env, layout, orders, agv_count):
        self.env, self.layout, self.orders = env, layout, orders
        self.resolver = Resolver(layout)
        n = len(layout.ids)
        self.holder = [-1] * n
        self.claimer = [-1] * n
        self.node_waiters = [[] for _ in range(n)]
        self.homes = layout.parks[:agv_count]
        self.node = list(self.homes)
        self.heading = [layout.start_heading(h) for h in self.homes]
        self.goal = [-1] * agv_count
        self.errand = [None] * agv_count      # "order", "park" or None
        self.task = [None] * agv_count        # index into orders
        self.phase = ["idle"] * agv_count     # idle, to_load, loaded, returning
        self.activity = ["idle"] * agv_count  # idle, moving, waiting, halted, servicing
        self.wake_event = [None] * agv_count
        self.waiting_for = [None] * agv_count
        self.plan = [None] * agv_count        # (goal, nodes, at)
        self.refuge_path = [[] for _ in range(agv_count)]
        self.back_off_since = [0.0] * agv_count
        self.yield_to = [[] for _ in range(agv_count)]
        self.yield_nodes = [0] * agv_count
        self.yield_until = [0.0] * agv_count
        self.nodes_driven = [0] * agv_count
        self.paused_at = [None] * agv_count
        self.move = [None] * agv_count        # (departed_s, length_m) while on an edge
        self.pool = []
        self.dispatch_scheduled = False
        self.events = self.moves = self.done = self.deadlocks = 0
        self.distance_m = 0.0
        self.records = [{"agv": None, "start_s": None, "pickup_s": None, "complete_s": None,
                         "distance_m": 0.0} for _ in orders]
        for agv, home in enumerate(self.homes):
            self.holder[home] = agv
        env.process(self.release_orders())
        for agv in range(agv_count):
            env.process(self.run_agv(agv))

    def count(self, event):
        self.events += 1
        return event

    # --- orders and dispatch
    def release_orders(self):
        for index, order in enumerate(self.orders):
            if order["release_s"] > self.env.now:
                yield self.count(self.env.timeout(order["release_s"] - self.env.now))
            self.pool.append(index)
            self.request_dispatch()

    def request_dispatch(self):
        if self.dispatch_scheduled:
            return
        self.dispatch_scheduled = True
        self.env.timeout(0).callbacks.append(self.dispatch)

    def available(self, agv):
        return (self.task[agv] is None and not self.refuge_path[agv]
                and self.activity[agv] in ("idle", "halted", "waiting"))

    def admissible(self):
        bays = self.layout.bay_mouth
        demand = {}
        for agv in range(len(self.node)):
            if self.goal[agv] in bays:
                demand[self.goal[agv]] = demand.get(self.goal[agv], 0) + 1
            if self.task[agv] is not None and self.phase[agv] == "to_load":
                unload = self.orders[self.task[agv]]["unload"]
                if unload in bays:
                    demand[unload] = demand.get(unload, 0) + 1
        offered = []
        for index in self.pool:
            load, unload = self.orders[index]["load"], self.orders[index]["unload"]
            if any(n in bays and demand.get(n, 0) >= MAX_AGVS_PER_BAY for n in (load, unload)):
                continue
            for n in (load, unload):
                if n in bays:
                    demand[n] = demand.get(n, 0) + 1
            offered.append(index)
        return offered

    def dispatch(self, _event=None):
        # fifo-nearest: in pool order, each order to the free AGV nearest its pickup.
        self.dispatch_scheduled = False
        if not self.pool:
            return
        free = [agv for agv in range(len(self.node)) if self.available(agv)]
        if not free:
            return
        for index in self.admissible():
            if not free:
                break
            field = self.layout.distance_field(self.orders[index]["load"])
            agv = min(free, key=lambda a: (field[self.node[a]], a))
            if field[self.node[agv]] == math.inf:
                continue
            free.remove(agv)
            self.assign(agv, index)

    def assign(self, agv, index):
        self.pool.remove(index)
        self.task[agv], self.phase[agv], self.errand[agv] = index, "to_load", "order"
        self.goal[agv] = self.orders[index]["load"]
        self.records[index]["agv"] = agv
        self.records[index]["start_s"] = self.env.now
        self.wake(agv)

    # --- waits
    def wake(self, agv):
        event = self.wake_event[agv]
        if event is not None and not event.triggered:
            event.succeed()

    def wake_later(self, agv, delay_s):
        self.env.timeout(delay_s).callbacks.append(lambda _e: self.wake(agv))

    def wait(self, agv, activity):
        self.activity[agv] = activity
        self.wake_event[agv] = self.env.event()
        return self.count(self.wake_event[agv])

    def release_node(self, agv, node):
        if self.holder[node] == agv:
            self.holder[node] = -1
        self.wake_all(node)

    def wake_all(self, node):
        waiters, self.node_waiters[node] = self.node_waiters[node], []
        for w in waiters:
            if self.activity[w] == "waiting":
                self.wake(w)

    def refusal(self, agv, here, to, bay_rule=True):
        """(blocker, node it waits for) when the move here -> to may not start now, else None."""
        h = self.holder[to]
        if h >= 0 and h != agv:
            return h, to
        c = self.claimer[to]
        if h < 0 and c >= 0 and c != agv:
            return c, to
        goal = self.goal[agv]
        if bay_rule and self.layout.bay_mouth.get(goal) == to and here != goal:
            for who in (self.holder[goal], self.claimer[goal]):
                if who >= 0 and who != agv:
                    return who, goal
        return None

    def start_wait(self, agv, blocker, node):
        self.waiting_for[agv] = blocker
        if agv not in self.node_waiters[node]:
            self.node_waiters[node].append(agv)
        self.activity[agv] = "waiting"
        self.detect_deadlock(agv)

    # --- the `shortest` policy
    def next_node(self, agv):
        here, goal = self.node[agv], self.goal[agv]
        plan = self.plan[agv]
        if plan is not None and plan[0] == goal:
            nodes, at = plan[1], plan[2]
            if at + 1 < len(nodes) and nodes[at + 1] == here:
                at += 1
                self.plan[agv] = (goal, nodes, at)
            if nodes[at] == here:
                return nodes[at + 1]
        nodes = self.layout.turn_aware_route(here, self.heading[agv], goal)
        self.plan[agv] = (goal, nodes, 0)
        return nodes[1]

    # --- an AGV's life
    def run_agv(self, agv):
        env = self.env
        while True:
            here = self.node[agv]
            if self.goal[agv] < 0:
                if self.pool:
                    self.request_dispatch()
                yield self.wait(agv, "idle")
                self.activity[agv] = "halted"
                continue
            if here == self.goal[agv]:
                yield from self.arrived_at_goal(agv)
                continue
            if (self.errand[agv] == "park" and self.pool and self.paused_at[agv] != env.now
                    and self.available(agv)):
                self.paused_at[agv] = env.now
                self.request_dispatch()
                yield self.count(env.timeout(0))
                continue
            if self.refuge_path[agv]:
                to = self.refuge_path[agv][0]
                refused = self.refusal(agv, here, to, bay_rule=False)
                if refused is None:
                    yield from self.drive(agv, to)
                    continue
                if env.now >= self.back_off_since[agv] + BACK_OFF_PATIENCE_S:
                    self.end_back_off(agv)
                    continue
                self.waiting_for[agv] = refused[0]
                self.node_waiters[refused[1]].append(agv)
                event = self.wait(agv, "waiting")
                self.wake_later(agv, self.back_off_since[agv] + BACK_OFF_PATIENCE_S - env.now)
                yield event
                self.waiting_for[agv] = None
                continue
            if self.yielding(agv):
                self.activity[agv] = "halted"
                yield self.count(env.timeout(HALT_S))
                continue
            to = self.next_node(agv)
            refused = self.refusal(agv, here, to)
            if refused is not None:
                event = self.wait(agv, "waiting")
                self.start_wait(agv, *refused)
                if self.refuge_path[agv]:  # it is the one to back off: no wait
                    continue
                yield event
                self.waiting_for[agv] = None
                continue
            yield from self.drive(agv, to)

    def drive(self, agv, to):
        env, layout = self.env, self.layout
        here = self.node[agv]
        slot = layout.slot_between[(here, to)]
        self.holder[to] = agv
        if self.claimer[to] == agv:
            self.claimer[to] = -1
        self.activity[agv] = "moving"
        edge = layout.heading[slot]
        turn = turn_angle_rad(self.heading[agv], edge)
        new_heading = edge
        if abs(turn) > BACKWARD_RAD:
            turn = turn_angle_rad(self.heading[agv], edge + math.pi)
            new_heading = math.remainder(edge + math.pi, 2 * math.pi)
        if abs(turn) > 0.0:
            yield self.count(env.timeout(abs(turn) / TURN_RADPS))
        self.heading[agv] = new_heading
        speed = min(CRUISE_MPS, layout.speed_mps[slot])
        length = layout.length_m[slot]
        arrive = self.count(env.timeout(length / speed))
        self.move[agv] = (env.now, length, speed)
        yield self.count(UrgentTimeout(env, min(FOLLOWING_GAP_M, length) / speed))
        self.release_node(agv, here)
        yield arrive
        self.move[agv] = None
        self.node[agv] = to
        self.moves += 1
        self.nodes_driven[agv] += 1
        self.distance_m += length
        if self.task[agv] is not None:
            self.records[self.task[agv]]["distance_m"] += length
        self.activity[agv] = "halted"
        path = self.refuge_path[agv]
        if path and path[0] == to:
            path.pop(0)
            if not path:  # at the refuge: it stays while the others drive past
                self.yield_until[agv] = env.now + YIELD_MAX_S

    def arrived_at_goal(self, agv):
        env = self.env
        if self.errand[agv] != "order":
            self.goal[agv], self.errand[agv], self.phase[agv] = -1, None, "idle"
            return
        index = self.task[agv]
        order = self.orders[index]
        self.activity[agv] = "servicing"
        loading = self.phase[agv] == "to_load"
        yield self.count(env.timeout(LOAD_S if loading else UNLOAD_S))
        if self.pool and self.node[agv] in self.layout.bay_mouth:
            self.request_dispatch()
        self.activity[agv] = "halted"
        if loading:
            self.records[index]["pickup_s"] = env.now
            self.phase[agv], self.goal[agv] = "loaded", order["unload"]
            return
        self.records[index]["complete_s"] = env.now
        self.done += 1
        self.task[agv] = None
        self.goal[agv], self.errand[agv], self.phase[agv] = self.homes[agv], "park", "returning"

    def book_cut_off_moves(self):
        """The part of each move under way at the end, as the engine books it."""
        for agv, move in enumerate(self.move):
            if move is not None:
                departed_s, length, speed = move
                share = min(1.0, (self.env.now - departed_s) / (length / speed))
                self.distance_m += length * share
                if self.task[agv] is not None:
                    self.records[self.task[agv]]["distance_m"] += length * share


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--layout", default=os.path.join(here, "..", "..", "data", "paper"))
    parser.add_argument("--orders", default=None, help="default: LAYOUT/orders.csv")
    parser.add_argument("--agvs", type=int, default=AGV_COUNT)
    parser.add_argument("--hours", type=float, default=SHIFT_S / 3600.0)
    parser.add_argument("--orders-out", default=None, help="write one CSV row per order (compare_orders.py)")
    args = parser.parse_args()

    layout = Layout(args.layout)
    orders = load_orders(args.orders or os.path.join(args.layout, "orders.csv"), layout)
    # Timed from here, as anchors_bench times the engine: the inputs are loaded.
    start = time.perf_counter()
    cpu_start = time.process_time()
    env = simpy.Environment()
    shift = Shift(env, layout, orders, args.agvs)
    env.run(until=args.hours * 3600.0)
    shift.book_cut_off_moves()
    wall_s = time.perf_counter() - start
    # CPU time too: the machine is shared, and wall time counts the waits for a core.
    cpu_s = time.process_time() - cpu_start
    if args.orders_out:
        write_orders(args.orders_out, shift, layout)
    print(json.dumps({"side": "simpy", "case": "paper-orders-csv", "simpy": simpy.__version__,
                      "agvs": args.agvs, "nodes": len(layout.ids), "orders": len(orders),
                      "orders_done": shift.done, "events": shift.events, "wall_s": round(wall_s, 4),
                      "cpu_s": round(cpu_s, 4), "events_per_s": round(shift.events / wall_s),
                      "events_per_cpu_s": round(shift.events / cpu_s), "moves": shift.moves,
                      "distance_m": round(shift.distance_m, 1), "deadlocks": shift.deadlocks,
                      "cpu_us_per_move": round(1e6 * cpu_s / max(shift.moves, 1), 3)}))


if __name__ == "__main__":
    main()
