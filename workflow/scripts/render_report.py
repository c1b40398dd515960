"""Adapter: execute the jupytext notebook paper/report.py and export it as one HTML page.

The notebook's cell tagged ``parameters`` holds defaults; the values of this job (input paths,
the config, provenance) are injected in a cell right after it, as papermill does. The page is
self-contained: figures are embedded as base64 PNGs and the template loads no scripts. It is
byte-identical between two builds of one commit: cells get fixed ids (nbformat would draw random
ones, which the HTML carries) and no execution times are recorded.

The kernel is a local child process, and it talks to this one over Unix-domain (IPC) sockets in a
private temporary folder instead of jupyter_client's default TCP on localhost: nothing listens on
a port, and ipykernel's "Kernel is running over TCP without encryption" warning, printed by every
build before, does not apply.
"""
import tempfile
from pathlib import Path

import jupytext
import nbformat
from nbclient import NotebookClient
from nbconvert import HTMLExporter
from traitlets.config import Config

from aeroservo.workflow import adapter
from aeroservo.tools.reporting import CONTENTS_PLACEHOLDER, table_of_contents


def with_parameters(notebook, parameters: dict, where: str):
    """``notebook`` with a cell assigning ``parameters`` inserted after its one ``parameters`` cell."""
    tagged = [i for i, cell in enumerate(notebook.cells) if "parameters" in cell.metadata.get("tags", [])]
    if len(tagged) != 1:
        raise ValueError(f"{where} must have exactly one cell tagged 'parameters', found {len(tagged)}")
    source = "# Parameters of this build (injected by workflow/scripts/render_report.py)\n" + "\n".join(
        f"{name} = {value!r}" for name, value in parameters.items())
    notebook.cells.insert(tagged[0] + 1, nbformat.v4.new_code_cell(source, metadata={"tags": ["injected-parameters"]}))
    return notebook


def render_html(notebook_path, parameters: dict, template, cwd=".") -> str:
    """Execute the percent-format notebook at ``notebook_path`` with ``parameters`` injected (in
    ``cwd``) and return its HTML page, exported with the nbconvert ``template`` (its index.html.j2).

    Deterministic: the same inputs give the same bytes. A page that carries the contents
    placeholder (``aeroservo.tools.reporting.CONTENTS_PLACEHOLDER``) gets its table of contents there,
    read from the exported page's own headings, so every link names an id the page has.
    """
    notebook = with_parameters(jupytext.read(notebook_path), parameters, str(notebook_path))
    for index, cell in enumerate(notebook.cells):
        cell["id"] = f"cell-{index}"
    with tempfile.TemporaryDirectory(prefix="aeroservo-kernel-") as sockets:
        # a path prefix per render (IPC's default, "kernel-ipc-<n>" in the working directory, is
        # the same name for every kernel, so two renders in one folder would share sockets)
        local = Config({"KernelManager": {"transport": "ipc", "ip": str(Path(sockets) / "kernel")}})
        NotebookClient(notebook, timeout=300, kernel_name="python3", allow_errors=False, record_timing=False,
                       resources={"metadata": {"path": str(Path(cwd).resolve())}}, config=local).execute()
    template = Path(template).resolve().parent
    exporter = HTMLExporter(extra_template_basedirs=[str(template.parent)], template_name=template.name,
                            exclude_input=True, exclude_input_prompt=True, exclude_output_prompt=True)
    html, _ = exporter.from_notebook_node(notebook, resources={"metadata": {"name": "aeroservo reproduction report"}})
    return table_of_contents(html) if CONTENTS_PLACEHOLDER in html else html


if __name__ == "__main__":  # a Snakemake job; importing this module (the tests) runs nothing
    log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
    inp = snakemake.input  # noqa: F821
    build = {
        "figures_yaml": inp.figures,
        "claims_csv": inp.claims,
        "verify_csv": inp.verify,
        "weighting_csv": inp.weighting,
        "sweep_csv": inp.sweep,
        "sweep_png": inp.sweep_png,
        "model_md": inp.model,
        "exact_flutter_csv": inp.exact_flutter,
        "rulegraph_png": inp.rulegraph,
        "search_summary_csv": inp.search_summary,
        "supported_csv": inp.supported,
        "answer_figures": [inp[f"answer_{fig}"] for fig in ("fig06", "fig07", "fig10", "fig13")],
        "figure_files": list(inp.images),
        "studies": list(snakemake.params.studies),  # noqa: F821
        "config": dict(snakemake.params.config),  # noqa: F821
        "provenance": {**adapter.git_state(), "lock_file": inp.lock, "lock_sha256": adapter.file_sha256(inp.lock)},
    }
    html = render_html(inp.notebook, build, inp.template)
    adapter.write_text(html, snakemake.output[0])  # noqa: F821
    log.info("wrote %s (%d bytes, %d figures embedded)", snakemake.output[0], len(html),  # noqa: F821
             html.count("data:image/png;base64"))
