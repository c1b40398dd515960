"""The pipeline's rule graph as a picture: an edge list in, a matplotlib Figure out.

Snakemake prints the graph (``snakemake --rulegraph``, Graphviz dot text); drawing it here with a
layered layout needs no Graphviz. Every step is deterministic: the same edges give the same
picture, whatever order Snakemake lists them in.
"""
from __future__ import annotations

import re

from matplotlib.figure import Figure

from ..figures.style import styled

__all__ = ["edges_from_dot", "layered_layout", "rule_graph_plot"]

_NODE = re.compile(r"^\s*(\d+)\s*\[\s*label\s*=\s*\"([^\"]+)\"", re.M)
_EDGE = re.compile(r"^\s*(\d+)\s*->\s*(\d+)", re.M)
# one rule defined once per share of its work (``assumption_variants_1of2``, as many as the run's
# cores): one node, so the graph is the same whatever core count built it
_SHARE = re.compile(r"_\d+of\d+$")


def edges_from_dot(dot: str) -> list[tuple[str, str]]:
    """The ``(upstream rule, downstream rule)`` pairs of a ``snakemake --rulegraph`` dot text, sorted.

    The rules of one job's shares (``<name>_<k>of<n>``) are one rule, ``<name>``.

    Parameters
    ----------
    dot : str
        Output of ``snakemake --rulegraph``.

    Raises
    ------
    ValueError
        If the text declares no rule, or an edge names an undeclared node.
    """
    labels = {node: _SHARE.sub("", label) for node, label in _NODE.findall(dot)}
    if not labels:
        raise ValueError("no rule found in the rule graph text (expected `snakemake --rulegraph` dot output)")
    try:
        return sorted({(labels[a], labels[b]) for a, b in _EDGE.findall(dot)})
    except KeyError as missing:
        raise ValueError(f"the rule graph has an edge from or to undeclared node {missing}") from None


def layered_layout(edges) -> dict[str, tuple[int, float]]:
    """Position of every rule: ``(layer, row)``, layer 0 for rules that need no other rule's output.

    A rule's layer is the length of the longest path to it, so every edge points to a later layer.
    Within a layer, rules are ordered by the mean row of their upstream rules (one barycentre
    sweep, ties by name), which keeps most edges short and uncrossed.

    Parameters
    ----------
    edges : sequence of (str, str)
        ``(upstream, downstream)`` rule pairs (:func:`edges_from_dot`).

    Raises
    ------
    ValueError
        If the edges contain a cycle (a rule graph never does).
    """
    nodes = sorted({n for edge in edges for n in edge})
    upstream = {n: sorted(a for a, b in edges if b == n) for n in nodes}
    layer = {}
    while len(layer) < len(nodes):
        ready = [n for n in nodes if n not in layer and all(u in layer for u in upstream[n])]
        if not ready:
            raise ValueError(f"the rule graph has a cycle among {sorted(set(nodes) - set(layer))}")
        for n in ready:
            layer[n] = 1 + max((layer[u] for u in upstream[n]), default=-1)
    position = {}
    for depth in range(max(layer.values()) + 1):
        members = [n for n in nodes if layer[n] == depth]
        key = {n: (sum(position[u][1] for u in upstream[n]) / len(upstream[n]) if upstream[n] else 0.0, n)
               for n in members}
        for row, n in enumerate(sorted(members, key=key.get)):
            position[n] = (depth, float(row))
    return position


@styled
def rule_graph_plot(edges, *, title: str | None = None) -> Figure:
    """The rule graph: one box per rule, layers left to right, an arrow per dependency.

    Parameters
    ----------
    edges : sequence of (str, str)
        ``(upstream rule, downstream rule)`` pairs, e.g. from :func:`edges_from_dot`.
    title : str, optional
        Figure title.
    """
    position = layered_layout(edges)
    n_layers = 1 + max(d for d, _ in position.values())
    n_rows = 1 + max(r for _, r in position.values())
    fig = Figure(figsize=(2.3 * n_layers + 0.5, 0.42 * n_rows + 1.0))
    ax = fig.add_axes((0.01, 0.01, 0.98, 0.92 if title else 0.98))
    boxes = {n: ax.text(2.3 * d, -r, n, ha="center", va="center", fontsize="small",
                        bbox={"boxstyle": "round,pad=0.3", "fc": "white", "ec": "tab:blue", "lw": 0.8})
             for n, (d, r) in position.items()}
    for a, b in edges:  # from the right edge of the upstream box to the left edge of the downstream one
        ax.annotate("", xy=(0.0, 0.5), xycoords=boxes[b], xytext=(1.0, 0.5), textcoords=boxes[a],
                    arrowprops={"arrowstyle": "->", "color": "grey", "lw": 0.6, "shrinkA": 2, "shrinkB": 2})
    ax.set_xlim(-1.1, 2.3 * (n_layers - 1) + 1.1)
    ax.set_ylim(-(n_rows - 1) - 0.6, 0.6)
    ax.axis("off")
    if title:
        fig.suptitle(title)
    return fig
