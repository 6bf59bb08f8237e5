"""Where each inertia of a driveline's stick diagram goes (node -> (x, row)).

Shafts (chains of couplings) are horizontal rows; a gear mesh (or a second shaft leaving
a node that already has two) starts a new row below, so lay shafts come below the input
shaft and the output below them (the paper's Figs. 4-5, Walker & Zhang 2014).
:func:`driveline_layout` is the layout :func:`dctvib.plotting.driveline.draw_driveline`
draws; a pure function of the network's topology (no values, no numerics).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

__all__ = ["driveline_layout"]

@dataclass(frozen=True)
class _Layout:
    """Where everything goes: node -> (x, row), the chains (rows of shafts) and the
    couplings drawn inside a chain (between neighbours)."""

    place: dict[str, tuple[float, int]]
    chains: tuple[tuple[str, ...], ...]
    inline: frozenset[str]  # coupling names drawn between neighbours of one chain
    columns: int  # columns the drawing takes, stubs to ground and input arrows included


def _pair_couplings(network):
    """Couplings between two nodes, as an adjacency map node -> [(other, coupling)]."""
    adj: dict[str, list[tuple[str, str]]] = {n: [] for n in network.node_names}
    for c in network.couplings:
        if c.b is not None:
            adj[c.a].append((c.b, c.name))
            adj[c.b].append((c.a, c.name))
    return adj


def _chains(network, first: str):
    """Split the shafts into chains: each connected group of shafts is cut into paths,
    the longest first (a shaft network that branches puts each branch on a row of its
    own). Deterministic: ties go to insertion order."""
    adj = _pair_couplings(network)
    order = {n: k for k, n in enumerate(network.node_names)}
    left = set(network.node_names)
    chains: list[tuple[str, ...]] = []
    inline: set[str] = set()

    def farthest(start, allowed):
        dist, prev, queue = {start: 0}, {start: None}, deque([start])
        while queue:
            n = queue.popleft()
            for m, _ in sorted(adj[n], key=lambda e: order[e[0]]):
                if m in allowed and m not in dist:
                    dist[m], prev[m] = dist[n] + 1, n
                    queue.append(m)
        end = max(dist, key=lambda n: (dist[n], -order[n]))
        return end, prev

    def group_of(start):
        seen, queue = {start}, deque([start])
        while queue:
            n = queue.popleft()
            for m, _ in adj[n]:
                if m in left and m not in seen:
                    seen.add(m)
                    queue.append(m)
        return seen

    starts = [first] + [n for n in network.node_names if n != first]
    while left:
        start = next(n for n in starts if n in left)
        group = group_of(start)
        # the path through the group's start when it is an end, else the longest path
        a = start if sum(m in group for m, _ in adj[start]) <= 1 else farthest(start,
                                                                                group)[0]
        b, prev = farthest(a, group)
        path = [b]
        while prev[path[-1]] is not None:
            path.append(prev[path[-1]])
        path = path[::-1]
        for u, v in zip(path, path[1:], strict=False):
            inline.update(name for m, name in adj[u] if m == v)
        chains.append(tuple(path))
        left -= set(path)
    return chains, inline


def _layout(network, first: str | None = None) -> _Layout:
    names = network.node_names
    if not names:
        return _Layout({}, (), frozenset(), 0)
    first = first if first in names else names[0]
    chains, inline = _chains(network, first)
    chain_of = {n: k for k, ch in enumerate(chains) for n in ch}
    # links between chains: gear meshes, then shafts that left a chain (branches)
    links: dict[int, list[tuple[str, str]]] = {k: [] for k in range(len(chains))}
    for g in network.gears:
        links[chain_of[g.reference]].append((g.reference, g.node))
        links[chain_of[g.node]].append((g.node, g.reference))
    for c in network.couplings:
        if c.b is not None and c.name not in inline:
            links[chain_of[c.a]].append((c.a, c.b))
            links[chain_of[c.b]].append((c.b, c.a))
    place: dict[str, tuple[float, int]] = {}
    rows: dict[int, list[tuple[float, float]]] = {}  # row -> occupied x spans

    def span(chain, x0):
        left, right = _stubs(network, chain)  # a ground or an input takes a column
        return x0 - left, x0 + len(chain) - 1 + right

    corridors: list[tuple[float, int, int]] = []  # (x, top row, bottom row) of a link

    def free(row, lo, hi):
        """No chain of that row within a column, no link passing through."""
        return all(hi + 1 < a or lo - 1 > b for a, b in rows.get(row, ())) and not any(
            top < row < bottom and lo - 0.5 <= x <= hi + 0.5 for x, top, bottom in corridors)

    def put(chain, x0, row):
        rows.setdefault(row, []).append(span(chain, x0))
        for i, n in enumerate(chain):
            place[n] = (float(x0 + i), row)

    placed: set[int] = set()
    order = list(range(len(chains)))
    while len(placed) < len(chains):
        root = next(k for k in order if k not in placed)
        chain = chains[root]
        if chain[-1] == first and len(chain) > 1:
            chain = chains[root] = chain[::-1]  # the engine at the left end
        put(chain, 0, 1 + max(rows, default=-1))
        placed.add(root)
        queue = deque([root])
        while queue:
            k = queue.popleft()
            for u, v in links[k]:
                j = chain_of[v]
                if j in placed:
                    continue
                chain = chains[j]
                if chain.index(v) > (len(chain) - 1) / 2:  # the linked node nearer the left
                    chain = chains[j] = chain[::-1]
                xu, ru = place[u]
                x0 = xu - chain.index(v)
                lo, hi = span(chain, x0)
                # the first free row below (the row after the last is always free)
                row = next(r for r in range(ru + 1, max(rows) + 2) if free(r, lo, hi))
                put(chain, x0, row)
                corridors.append((xu, ru, row))
                placed.add(j)
                queue.append(j)
    shift = min(a for spans in rows.values() for a, _ in spans)
    place = {n: (x - shift, r) for n, (x, r) in place.items()}
    columns = 1 + round(max(b for spans in rows.values() for _, b in spans) - shift)
    return _Layout(place, tuple(chains), frozenset(inline), columns)


def driveline_layout(network, first: str | None = None) -> dict[str, tuple[float, int]]:
    """Where each inertia of a driveline's stick diagram goes: node -> (x, row).

    Shafts (couplings between two nodes) are cut into chains, each drawn on one row with
    neighbours in adjacent columns (``x`` differs by 1); a chain reached through a gear
    mesh (or a shaft branching off a chain) goes on a row below, with the meshing node in
    the column of its partner where that row is free, so lay shafts come below the input
    shaft. A chain starts where no earlier chain of that row is within one column, and no
    mesh passes through another row's chain where a free row allows. Deterministic: the
    same network gives the same layout.

    Parameters
    ----------
    network : dctvib.model.TorsionalNetwork
        The driveline.
    first : str, optional
        Node whose chain is row 0, at its left end (the engine); default the first
        inertia.

    Returns
    -------
    dict
        Node name -> (x in columns, >= 0; row, 0 at the top).
    """
    place = _layout(network, first).place
    return {n: place[n] for n in network.node_names}


def _stubs(network, chain) -> tuple[bool, bool]:
    """Whether a chain's drawing reaches a column beyond its left and its right end: a
    shaft to ground (:func:`_ground_side`) or a torque input arrow (:func:`_input_side`)
    on its end node."""
    left = right = False
    for i, n in enumerate(chain):
        for c in network.couplings:
            if c.a == n and c.b is None:
                side = _ground_side(chain, i)
                left, right = left or side < 0, right or side > 0
    for i, n in enumerate(chain):
        for inp in network.inputs:
            if inp.node == n:
                side = _input_side(network, chain, i)
                left, right = left or side < 0, right or side > 0
    return left, right


def _input_side(network, chain, i: int) -> int:
    """Where the arrow of a torque input on ``chain[i]`` comes from: -1 left (a first
    node), +1 right (a last one), 0 diagonally from below (a middle node, or an end
    whose side a shaft to ground takes)."""
    ground = {_ground_side(chain, i) for c in network.couplings
              if c.a == chain[i] and c.b is None}
    if i == 0 and -1 not in ground and (len(chain) > 1 or 1 in ground):
        return -1
    if i == len(chain) - 1 and 1 not in ground:
        return 1
    return 0


def _ground_side(chain, i: int) -> int:
    """Where a grounded shaft on node ``chain[i]`` goes: +1 right (the chain's last
    node), -1 left (its first), 0 down (a middle node)."""
    if i == len(chain) - 1:
        return 1
    return -1 if i == 0 else 0
