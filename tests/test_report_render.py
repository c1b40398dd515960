"""The reproduction report is byte-identical between builds, its headings render, and it shows the rule graph."""
import random
import re
from pathlib import Path

import jupytext
import pandas as pd
import pytest
from matplotlib.figure import Figure
from nbconvert import HTMLExporter

from aeroservo.tools.rulegraph import edges_from_dot, layered_layout, rule_graph_plot
from render_report import render_html

ROOT = Path(__file__).resolve().parents[1]
TEMPLATE = ROOT / "paper" / "report_template" / "index.html.j2"
NOTEBOOK = '''# %% [markdown]
# # A report

# %% tags=["parameters"]
value = 1

# %%
from IPython.display import HTML, display
display(HTML(f"<p>value is {value}</p>"))
'''


def test_two_renders_are_byte_identical_with_fixed_cell_ids(tmp_path):
    notebook = tmp_path / "report.py"
    notebook.write_text(NOTEBOOK)
    first, second = (render_html(notebook, {"value": 42}, TEMPLATE, cwd=tmp_path) for _ in range(2))
    assert first == second
    assert "value is 42" in first
    # three cells and the injected one, numbered in order (nbformat would draw random ids)
    assert re.findall(r'id="cell-id=([^"]+)"', first) == ["cell-0", "cell-1", "cell-2", "cell-3"]


def test_the_kernel_runs_over_local_sockets_without_the_tcp_warning(tmp_path, capfd, monkeypatch):
    """Every build printed ipykernel's "Kernel is running over TCP without encryption" (issue 19)."""
    notebook = tmp_path / "report.py"
    notebook.write_text(NOTEBOOK)
    monkeypatch.chdir(tmp_path)
    assert "value is 7" in render_html(notebook, {"value": 7}, TEMPLATE, cwd=tmp_path)
    printed = capfd.readouterr()
    assert "over TCP" not in printed.err + printed.out, printed.err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["report.py"], "the kernel's sockets are left behind"


def test_a_notebook_without_one_parameters_cell_is_refused(tmp_path):
    notebook = tmp_path / "report.py"
    notebook.write_text(NOTEBOOK.replace(' tags=["parameters"]', ""))
    with pytest.raises(ValueError, match="exactly one cell tagged 'parameters', found 0"):
        render_html(notebook, {}, TEMPLATE, cwd=tmp_path)


REPORT_NOTEBOOK = ROOT / "paper" / "report.py"


def test_no_heading_of_the_report_is_hidden_in_a_code_cell():
    # a markdown line left in a code cell ("# ## ...") is a comment: its text never renders
    hidden = [(index, line) for index, cell in enumerate(jupytext.read(REPORT_NOTEBOOK).cells)
              if cell.cell_type == "code" for line in cell.source.splitlines() if re.match(r"# #+ ", line)]
    assert not hidden, f"markdown headings inside code cells of paper/report.py: {hidden}"


def test_the_search_section_renders_as_a_heading():
    exporter = HTMLExporter(template_name=TEMPLATE.parent.name, extra_template_basedirs=[str(TEMPLATE.parents[1])],
                            exclude_input=True)
    page, _ = exporter.from_notebook_node(jupytext.read(REPORT_NOTEBOOK))
    assert re.search(r"<h2[^>]*>Which reconstruction does the paper support\?", page)


DOT = '''digraph snakemake_dag {
    0[label = "all", color = "0.1 0.6 0.85", style="rounded"];
    1[label = "fig07", color = "0.2 0.6 0.85", style="rounded"];
    2[label = "airfoil_tailoring", color = "0.3 0.6 0.85", style="rounded"];
    3[label = "report", color = "0.4 0.6 0.85", style="rounded"];
    1 -> 0
    2 -> 1
    1 -> 3
    2 -> 3
    3 -> 0
}'''


def test_rule_graph_edges_are_read_from_snakemakes_dot_text():
    assert edges_from_dot(DOT) == [("airfoil_tailoring", "fig07"), ("airfoil_tailoring", "report"),
                                   ("fig07", "all"), ("fig07", "report"), ("report", "all")]
    with pytest.raises(ValueError, match="no rule found"):
        edges_from_dot("digraph {}")
    with pytest.raises(ValueError, match="undeclared node '7'"):
        edges_from_dot(DOT.replace("3 -> 0", "7 -> 0"))


def test_rule_graph_is_the_same_for_any_number_of_variant_shares():
    def shares(n):  # assumption_variants defined once per core: n nodes between 2 and 3
        nodes = "".join(f'    {4 + k}[label = "assumption_variants_{k + 1}of{n}"];\n' for k in range(n))
        edges = "".join(f"    2 -> {4 + k}\n    {4 + k} -> 3\n" for k in range(n))
        return DOT.replace("    1 -> 0", nodes + edges + "    1 -> 0")
    assert edges_from_dot(shares(1)) == edges_from_dot(shares(2)) == edges_from_dot(shares(5))
    assert ("assumption_variants", "report") in edges_from_dot(shares(2))


def test_layered_layout_puts_every_edge_forward_whatever_the_edge_order():
    edges = edges_from_dot(DOT)
    layout = layered_layout(edges)
    assert layout == {"airfoil_tailoring": (0, 0.0), "fig07": (1, 0.0), "report": (2, 0.0), "all": (3, 0.0)}
    shuffled = list(edges)
    random.Random(1).shuffle(shuffled)
    assert layered_layout(shuffled) == layout
    with pytest.raises(ValueError, match="cycle"):
        layered_layout(edges + [("all", "airfoil_tailoring")])


def test_rule_graph_plot_draws_one_box_per_rule():
    fig = rule_graph_plot(edges_from_dot(DOT), title="graph")
    assert isinstance(fig, Figure)
    assert sorted(t.get_text() for t in fig.axes[0].texts if t.get_text()) == ["airfoil_tailoring", "all", "fig07", "report"]


def test_built_rule_graph_names_the_pipelines_dependencies():
    path = ROOT / "results" / "dag" / "rulegraph.csv"
    if not path.exists():
        pytest.skip("needs a built pipeline (results/dag/rulegraph.csv): run `.venv/bin/snakemake -j2` first")
    edges = set(pd.read_csv(path).itertuples(index=False, name=None))
    assert {("airfoil_tailoring", "figures_paper"), ("cost_grid", "figures_paper"), ("rulegraph", "report"),
            ("report", "all")} <= edges
