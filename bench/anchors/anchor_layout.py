"""The layout side of the SimPy anchor (simpy_shift.py): the warehouse graph
read from a layout folder (nodes.csv, edges.csv) and the route searches the
engine makes on it, written again in Python so that both models drive the
same routes:

- `turn_aware_route`: the `shortest` policy's A* over arcs with a turn penalty
  of 1 m per radian (graph/src/heading_search.cpp), arcs numbered as the
  engine numbers them (2 * aisle, 2 * aisle + 1 for the way back). The
  engine's heap orders entries by estimate alone, this one by (estimate,
  cost, arc): on the paper shift both give the same routes (the same moves
  and metres, checked both ways), and tuples are what heapq is fast with;
- `distance_field`: route metres to a target from every node (a reverse
  Dijkstra, cached per target), what fifo-nearest compares;
- `shortest_route`: plain shortest route by metres (the resolver's "way" of an
  AGV, whose nodes a refuge may not lie on);
- `bays`: one-node cul-de-sacs and their mouths (graph/cul_de_sacs.hpp), for
  the bay admission rule and the dispatcher's work-in-progress limit.
"""

import csv
import heapq
import math
import os

TURN_PENALTY_M_PER_RAD = 1.0
STRAIGHT_TOLERANCE_RAD = math.radians(1.0)
INF = float("inf")


def turn_angle_rad(from_rad, to_rad):
    d = math.remainder(to_rad - from_rad, 2.0 * math.pi)
    if d <= -math.pi:
        d += 2.0 * math.pi
    return d


def turn_penalty_m(abs_turn_rad):
    return 0.0 if abs_turn_rad <= STRAIGHT_TOLERANCE_RAD else TURN_PENALTY_M_PER_RAD * abs_turn_rad


class Layout:
    def __init__(self, folder):
        self.ids, self.kind, self.x, self.y = [], [], [], []
        self.index = {}
        with open(os.path.join(folder, "nodes.csv"), newline="") as f:
            for row in csv.DictReader(f):
                self.index[row["id"]] = len(self.ids)
                self.ids.append(row["id"])
                self.kind.append(row["kind"])
                self.x.append(float(row["x_m"]))
                self.y.append(float(row["y_m"]))
        n = len(self.ids)
        # Arc slots as the engine numbers them; tail -1 marks a one-way aisle's missing way back.
        self.tail, self.head, self.length_m, self.speed_mps, self.heading = [], [], [], [], []
        with open(os.path.join(folder, "edges.csv"), newline="") as f:
            for row in csv.DictReader(f):
                u, v = self.index[row["from"]], self.index[row["to"]]
                length = float(row["length_m"]) if row["length_m"] else math.hypot(
                    self.x[v] - self.x[u], self.y[v] - self.y[u])
                speed = float(row["max_speed_mps"]) if row["max_speed_mps"] else INF
                self._add_slot(u, v, length, speed)
                if row["direction"] == "both":
                    self._add_slot(v, u, length, speed)
                else:
                    self._add_slot(-1, -1, length, speed)
        # out_slots[n]: slots leaving n in slot order (the engine's CSR and arcs_from order).
        self.out_slots = [[] for _ in range(n)]
        self.in_slots = [[] for _ in range(n)]
        for slot, u in enumerate(self.tail):
            if u >= 0:
                self.out_slots[u].append(slot)
                self.in_slots[self.head[slot]].append(slot)
        self.slot_between = {}
        for slot, u in enumerate(self.tail):
            if u >= 0:
                self.slot_between.setdefault((u, self.head[slot]), slot)
        self.heuristic_scale = min(self.length_m[s] / self._straight(self.tail[s], self.head[s])
                                   for s in range(len(self.tail)) if self.tail[s] >= 0)
        # Per slot, the slots that may follow it with the turn penalty between them, computed
        # once: the search adds the same two terms in the same order as the engine's.
        self.successors = [[(nxt, self.length_m[nxt],
                             turn_penalty_m(abs(turn_angle_rad(self.heading[s], self.heading[nxt]))))
                            for nxt in self.out_slots[self.head[s]]] if self.tail[s] >= 0 else []
                           for s in range(len(self.tail))]
        self.parks = sorted((i for i in range(n) if self.kind[i] == "park"), key=lambda i: self.ids[i])
        self._fields = {}
        self._find_bays()

    def _add_slot(self, u, v, length, speed):
        self.tail.append(u)
        self.head.append(v)
        self.length_m.append(length)
        self.speed_mps.append(speed)
        self.heading.append(math.atan2(self.y[v] - self.y[u], self.x[v] - self.x[u]) if u >= 0 else 0.0)

    def _straight(self, a, b):
        dx, dy = self.x[a] - self.x[b], self.y[a] - self.y[b]
        return math.sqrt(dx * dx + dy * dy)

    def neighbours(self, n):
        return [self.head[s] for s in self.out_slots[n]]

    def start_heading(self, home):
        """Facing out of the park spur, along the first arc leaving it (as the engine places AGVs)."""
        slots = self.out_slots[home]
        return self.heading[slots[0]] if slots else 0.0

    def _find_bays(self):
        """bay node -> its mouth, for one-node cul-de-sacs (graph/src/cul_de_sacs.cpp)."""
        n = len(self.ids)
        both = [set() for _ in range(n)]
        any_way = [set() for _ in range(n)]
        for slot, u in enumerate(self.tail):
            if u < 0:
                continue
            v = self.head[slot]
            any_way[u].add(v)
            any_way[v].add(u)
            if (v, u) in self.slot_between:
                both[u].add(v)
        self.bay_mouth = {}
        self.in_sac = {}
        for dead_end in range(n):
            if len(any_way[dead_end]) != 1 or len(both[dead_end]) != 1:
                continue
            chain, prev, node = [dead_end], dead_end, next(iter(both[dead_end]))
            while len(any_way[node]) == 2 and len(both[node]) == 2:
                chain.append(node)
                prev, node = node, next(x for x in both[node] if x != prev)
                if node == dead_end:
                    break
            if len(any_way[node]) < 3:
                continue  # a single line without a junction: no mouth
            for c in chain:
                self.in_sac[c] = dead_end
            if len(chain) == 1:
                self.bay_mouth[dead_end] = node

    def turn_aware_route(self, start, heading, goal):
        """Nodes from start to goal, the `shortest` policy's route (None when unreachable)."""
        if start == goal:
            return [start]
        gx, gy, scale = self.x[goal], self.y[goal], self.heuristic_scale
        x, y, head, tail, length, hdg = self.x, self.y, self.head, self.tail, self.length_m, self.heading
        cost, pred = {}, {}
        queue = []

        def push(slot, g, before):
            if g >= cost.get(slot, INF):
                return
            cost[slot] = g
            pred[slot] = before
            v = head[slot]
            dx, dy = x[v] - gx, y[v] - gy
            heapq.heappush(queue, (g + scale * math.sqrt(dx * dx + dy * dy), g, slot))

        for slot in self.out_slots[start]:
            push(slot, length[slot] + turn_penalty_m(abs(turn_angle_rad(heading, hdg[slot]))), -1)
        while queue:
            _, pushed_g, slot = heapq.heappop(queue)
            g = cost[slot]
            if pushed_g > g:
                continue
            if head[slot] == goal:
                nodes = []
                while slot >= 0:
                    nodes.append(head[slot])
                    first = slot
                    slot = pred[slot]
                nodes.append(tail[first])
                nodes.reverse()
                return nodes
            for nxt, length_m, penalty_m in self.successors[slot]:
                push(nxt, g + length_m + penalty_m, slot)
        return None

    def distance_field(self, target):
        """Route metres from every node to target; one reverse Dijkstra per target, cached."""
        field = self._fields.get(target)
        if field is not None:
            return field
        field = [INF] * len(self.ids)
        field[target] = 0.0
        heap = [(0.0, target)]
        while heap:
            d, v = heapq.heappop(heap)
            if d > field[v]:
                continue
            for slot in self.in_slots[v]:
                u, nd = self.tail[slot], d + self.length_m[slot]
                if nd < field[u]:
                    field[u] = nd
                    heapq.heappush(heap, (nd, u))
        self._fields[target] = field
        return field

    def shortest_route(self, start, goal):
        """Nodes of a shortest route by metres (start included); [start] when none.

        Boost's astar_search as the engine's RoutePlanner runs it: a 4-ary heap
        on the estimate with decrease-key, vertices reopened when a shorter way
        reaches them after they were closed. Its order decides between routes
        of equal length, and a refuge may not lie on the route it picks."""
        if start == goal:
            return [start]
        gx, gy, scale = self.x[goal], self.y[goal], self.heuristic_scale
        x, y = self.x, self.y
        dist, estimate, prev, colour = {start: 0.0}, {}, {}, {}
        heap, where = _QuadHeap(estimate), None

        def h(v):
            dx, dy = x[v] - gx, y[v] - gy
            return scale * math.sqrt(dx * dx + dy * dy)

        estimate[start] = h(start)
        colour[start] = "gray"
        heap.push(start)
        while heap.data:
            u = heap.pop()
            if u == goal:
                where = u
                break
            du = dist[u]
            for slot in self.out_slots[u]:
                v = self.head[slot]
                nd = du + self.length_m[slot]
                c = colour.get(v)
                if nd < dist.get(v, INF):
                    dist[v] = nd
                    prev[v] = u
                    estimate[v] = nd + h(v)
                    if c is None or c == "black":
                        colour[v] = "gray"
                        heap.push(v)
                    else:
                        heap.update(v)
                elif c is None:  # white and not relaxed (never: its distance is infinite)
                    colour[v] = "gray"
                    heap.push(v)
            colour[u] = "black"
        if where is None:
            return [start]
        nodes = [goal]
        while nodes[-1] != start:
            nodes.append(prev[nodes[-1]])
        nodes.reverse()
        return nodes


class _QuadHeap:
    """boost::d_ary_heap_indirect<Vertex, 4>: ties are settled as Boost settles them."""

    def __init__(self, key):
        self.key, self.data, self.index = key, [], {}

    def push(self, v):
        self.data.append(v)
        self.index[v] = len(self.data) - 1
        self._up(len(self.data) - 1)

    def update(self, v):
        self._up(self.index[v])

    def pop(self):
        data = self.data
        top = data[0]
        del self.index[top]
        last = data.pop()
        if data:
            data[0] = last
            self.index[last] = 0
            self._down()
        return top

    def _up(self, i):
        data, key, index = self.data, self.key, self.index
        moving = data[i]
        k = key[moving]
        while i > 0:
            parent = (i - 1) // 4
            if not k < key[data[parent]]:
                break
            data[i] = data[parent]
            index[data[i]] = i
            i = parent
        data[i] = moving
        index[moving] = i

    def _down(self):
        data, key, index = self.data, self.key, self.index
        size = len(data)
        i = 0
        moving = data[0]
        k = key[moving]
        while True:
            first = 4 * i + 1
            if first >= size:
                break
            best = first
            best_k = key[data[first]]
            for c in range(first + 1, min(first + 4, size)):
                if key[data[c]] < best_k:
                    best, best_k = c, key[data[c]]
            if not best_k < k:
                break
            data[i] = data[best]
            index[data[i]] = i
            i = best
        data[i] = moving
        index[moving] = i
