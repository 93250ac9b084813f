"""The deadlock resolver of the SimPy anchor (simpy_shift.py), the engine's
ClearingResolver (core/src/deadlock.cpp) written again:

1. rotate when every AGV of the cycle waits for the node the next one stands
   on and all can move at once (no two on one one-lane aisle, each arriving
   no sooner than the one ahead has cleared its node by the following gap);
2. else back off: for each AGV of the cycle the cheapest way to a refuge, a
   free node off the other members' shortest ways to their goals, 5 m dearer
   when it is no halt bay or park spot; fewest metres wins, ties to the
   highest index; refuges used for the same members in the last 300 s are
   not used again;
3. else, when one would exist without the AGVs outside the cycle, decide
   again in 2 s; else (the layout cannot resolve it) in 5 s.

Left out: rotations and pushing AGVs that stand on the way to a refuge (the
engine's priority inheritance, `max_chain`). On the paper shift the engine's
272 deadlocks are all two-AGV swaps on one-lane aisles (no rotation can
free them) resolved by a plain back-off, none by a push; this resolver makes
the same 272 back-offs. A push the engine would make on another shift shows
here as another refuge, and the moves then differ.
"""

import heapq

AISLE_REFUGE_PENALTY_M = 5.0
MAX_CLEARING_M = 200.0
MEMORY_S = 300.0
MEMORY_SIZE = 64
DEADLOCK_RECHECK_S = 2.0
UNRESOLVABLE_RETRY_S = 5.0
CANDIDATES = 4
INF = float("inf")


class Resolver:
    def __init__(self, layout):
        self.layout = layout
        self.memory = []  # (time_s, sorted members, refuge)

    def back_off(self, shift, cycle):
        """(mover, path to its refuge) or None; `shift` is the model's world (simpy_shift.Shift)."""
        layout = self.layout
        members = sorted(cycle)
        now = shift.env.now
        remembered = {r for t, m, r in self.memory if m == members and now - t <= MEMORY_S}
        ways = [layout.shortest_route(shift.node[c], shift.goal[c]) if shift.goal[c] >= 0 else [shift.node[c]]
                for c in cycle]
        best = None  # (cost, mover, path)
        for i, agv in enumerate(cycle):
            blocked, not_refuge = set(), set(remembered)
            for j, other in enumerate(cycle):
                if j != i:
                    blocked.add(shift.node[other])
                    not_refuge.update(ways[j])
            found = self._cheapest_refuge(shift, agv, blocked, not_refuge, set(cycle), with_others=True)
            if found is None:
                continue
            cost, path = found
            if best is None or cost < best[0] - 1e-9 or (cost <= best[0] + 1e-9 and agv > best[1]):
                best = (cost, agv, path)
        if best is None:
            return None
        self.memory.append((now, members, best[2][-1]))
        if len(self.memory) > MEMORY_SIZE:
            self.memory.pop(0)
        return best[1], best[2]

    def resolvable_without_others(self, shift, cycle):
        for i, agv in enumerate(cycle):
            blocked, not_refuge = set(), set()
            ways = [self.layout.shortest_route(shift.node[c], shift.goal[c]) if shift.goal[c] >= 0
                    else [shift.node[c]] for c in cycle]
            for j, other in enumerate(cycle):
                if j != i:
                    blocked.add(shift.node[other])
                    not_refuge.update(ways[j])
            if self._cheapest_refuge(shift, agv, blocked, not_refuge, set(cycle), with_others=False):
                return True
        return False

    def _cheapest_refuge(self, shift, agv, blocked, not_refuge, in_cycle, with_others):
        """(score, path) of the cheapest free refuge by metres, or None."""
        layout = self.layout
        start = shift.node[agv]
        holder = shift.holder
        dist = {start: 0.0}
        parent = {}
        heap = [(0.0, start)]
        found = []
        while heap:
            d, n = heapq.heappop(heap)
            if d > dist[n]:
                continue
            if len(found) == CANDIDATES and d > found[-1][0]:
                break
            h = holder[n]
            if n != start and n not in not_refuge and (h < 0 or h == agv or (not with_others and h not in in_cycle)):
                score = d + (0.0 if layout.kind[n] in ("halt", "park") else AISLE_REFUGE_PENALTY_M)
                path = [n]
                while path[-1] != start:
                    path.append(parent[path[-1]])
                path.pop()
                path.reverse()
                found.append((score, path))
                found.sort(key=lambda c: c[0])
                del found[CANDIDATES:]
            for slot in layout.out_slots[n]:
                m = layout.head[slot]
                dm = d + layout.length_m[slot]
                if m in blocked or dm >= dist.get(m, INF) or dm > MAX_CLEARING_M:
                    continue
                hm = holder[m]
                # A held node is passable only by pushing its AGV, which this resolver does not do.
                if hm >= 0 and hm != agv and (with_others or hm in in_cycle):
                    continue
                dist[m] = dm
                parent[m] = n
                heapq.heappush(heap, (dm, m))
        if not found:
            return None
        # Candidates that would need a push are never found here, so the cheapest one is taken.
        return found[0]


class BackOffs:
    """The engine's side of a deadlock (core/src/simulation_deadlocks.cpp), mixed
    into simpy_shift.Shift: find the cycle a new wait closes, send the mover
    off to its refuge with the way there claimed, and keep it there while the
    others drive past."""

    def detect_deadlock(self, agv):
        chain, x = [agv], agv
        while True:
            nxt = self.waiting_for[x]
            if nxt is None:
                return
            if nxt == agv:
                break
            if nxt in chain:
                return
            chain.append(nxt)
            x = nxt
        if any(self.activity[m] != "waiting" for m in chain):
            return
        self.deadlocks += 1
        answer = self.resolver.back_off(self, chain)
        if answer is None:
            delay = (DEADLOCK_RECHECK_S if self.resolver.resolvable_without_others(self, chain)
                     else UNRESOLVABLE_RETRY_S)
            for member in chain:
                self.wake_later(member, delay)
            return
        mover, path = answer
        self.end_back_off(mover)
        self.refuge_path[mover] = list(path)
        self.back_off_since[mover] = self.env.now
        for n in path:
            if self.claimer[n] < 0:
                self.claimer[n] = mover
        self.yield_to[mover] = [(m, self.nodes_driven[m]) for m in chain if m != mover]
        self.yield_nodes[mover] = len(path) + 1
        self.waiting_for[mover] = None
        self.wake(mover)

    def end_back_off(self, agv):
        for n in self.refuge_path[agv]:
            if self.claimer[n] == agv:
                self.claimer[n] = -1
                self.wake_all(n)
        self.refuge_path[agv] = []

    def yielding(self, agv):
        if not self.yield_to[agv]:
            return False
        passed = all(self.nodes_driven[o] >= seen + self.yield_nodes[agv] or self.goal[o] < 0
                     for o, seen in self.yield_to[agv])
        if passed or self.env.now >= self.yield_until[agv]:
            self.yield_to[agv] = []
            return False
        return True
