"""Independent oracles for the tests: the search graphs (networkx), footprints by brute
force for the stack, and a graph wrapper that counts edge scans.

The networkx grid here is built from the cost array alone, by its own loops over the
Moving AI rules, without calling GridGraph, so a bug in GridGraph's numpy construction or
its edge updates cannot hide behind the same bug in the oracle.
"""

from __future__ import annotations

import math

import networkx as nx
import numpy as np

SCALE = 13860


def free_edge(length: float) -> int:
    return math.ceil(SCALE * length - 1e-9)


def nx_grid(cost: np.ndarray) -> nx.DiGraph:
    """Directed networkx graph of an 8-connected grid with no corner cutting.

    Nodes are ``y * width + x``; an edge between cells with multipliers a and b costs
    ``max(free cost, ceil(SCALE * length * (a + b) / 2))``; lethal (inf) cells have no
    edges.
    """
    h, w = cost.shape
    G = nx.DiGraph()
    G.add_nodes_from(range(h * w))
    for y in range(h):
        for x in range(w):
            if math.isinf(cost[y, x]):
                continue
            for dy in (-1, 0, 1):
                for dx in (-1, 0, 1):
                    if dx == dy == 0:
                        continue
                    tx, ty = x + dx, y + dy
                    if not (0 <= tx < w and 0 <= ty < h) or math.isinf(cost[ty, tx]):
                        continue
                    if dx and dy and (math.isinf(cost[y, tx]) or math.isinf(cost[ty, x])):
                        continue
                    length = math.sqrt(2) if dx and dy else 1.0
                    mean = (cost[y, x] + cost[ty, tx]) / 2
                    c = max(free_edge(length), math.ceil(SCALE * length * mean - 1e-9))
                    G.add_edge(y * w + x, ty * w + tx, weight=c)
    return G


def nx_cost(G: nx.DiGraph, s, t) -> float:
    """Dijkstra cost from s to t, ``inf`` when t is unreachable."""
    try:
        return nx.dijkstra_path_length(G, s, t, weight="weight")
    except nx.NetworkXNoPath:
        return math.inf


def random_costs(rng: np.random.Generator, h: int, w: int, p_lethal=0.25, p_danger=0.2,
                 danger=(1.5, 2.0, 5.0)) -> np.ndarray:
    """A random cost array with lethal and dangerous cells."""
    u = rng.random((h, w))
    cost = np.ones((h, w))
    cost[u < p_lethal + p_danger] = rng.choice(danger, size=(h, w))[u < p_lethal + p_danger]
    cost[u < p_lethal] = math.inf
    return cost


def path_cost(graph, path) -> float:
    """Sum of the graph's current edge costs along ``path`` (inf if an edge is missing)."""
    total = 0
    for a, b in zip(path, path[1:]):
        total += dict(graph.successors(a)).get(b, math.inf)
    return total


# -- footprints, by brute force (the stack's collision checks) ---------------------------
def box(x, y, th, length, width):
    """The 4 corners of a ``length`` x ``width`` rectangle centred at (x, y), heading th."""
    c, s = math.cos(th), math.sin(th)
    pts = [(length / 2, width / 2), (-length / 2, width / 2), (-length / 2, -width / 2),
           (length / 2, -width / 2)]
    return np.array([(x + c * a - s * b, y + s * a + c * b) for a, b in pts])


def ego_box(pose):
    """Boss's footprint (5.1 x 2.0 m, rear axle 1.0 m from the back) at a rear-axle pose."""
    x, y, th = pose[:3]
    shift = 5.1 / 2 - 1.0                     # rear axle -> footprint centre
    return box(x + shift * math.cos(th), y + shift * math.sin(th), th, 5.1, 2.0)


def samples(poly, n=15):
    """Points filling a rectangle given by its 4 corners."""
    a, b, d = poly[0], poly[1], poly[3]
    u, v = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n))
    return a + u.ravel()[:, None] * (b - a) + v.ravel()[:, None] * (d - a)


def inside(points, poly):
    """Points strictly inside a convex polygon (either orientation)."""
    e = np.roll(poly, -1, axis=0) - poly
    rel = points[:, None, :] - poly[None, :, :]
    cross = e[None, :, 0] * rel[..., 1] - e[None, :, 1] * rel[..., 0]
    return np.all(cross > 1e-9, axis=1) | np.all(cross < -1e-9, axis=1)


class SuccessorCounter:
    """A graph that counts its ``successors()`` calls (edge scans, rhs rescans) in
    ``scans`` and passes everything else on to the graph it wraps."""

    def __init__(self, graph):
        self.graph, self.scans = graph, 0

    def __getattr__(self, name):
        return getattr(self.graph, name)

    def successors(self, s):
        self.scans += 1
        return self.graph.successors(s)
