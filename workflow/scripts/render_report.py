"""Adapter: execute the jupytext notebook paper/report.py and export it as one HTML page.

The notebook's cell tagged ``parameters`` holds defaults; the values of this job (input paths,
the config, provenance) are injected in a cell right after it, as papermill does. The page is
self-contained: figures are embedded as base64 PNGs and the template loads no scripts.
"""
from pathlib import Path

import jupytext
import nbformat
from nbclient import NotebookClient
from nbconvert import HTMLExporter

import adapter

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
inp = snakemake.input  # noqa: F821
parameters = {
    "figures_yaml": inp.figures,
    "claims_csv": inp.claims,
    "verify_csv": inp.verify,
    "weighting_csv": inp.weighting,
    "sweep_csv": inp.sweep,
    "sweep_png": inp.sweep_png,
    "model_md": inp.model,
    "exact_flutter_csv": inp.exact_flutter,
    "figure_files": list(inp.images),
    "config": dict(snakemake.params.config),  # noqa: F821
    "provenance": {**adapter.git_state(), "lock_file": inp.lock, "lock_sha256": adapter.file_sha256(inp.lock)},
}

notebook = jupytext.read(inp.notebook)
tagged = [i for i, cell in enumerate(notebook.cells) if "parameters" in cell.metadata.get("tags", [])]
if len(tagged) != 1:
    raise ValueError(f"{inp.notebook} must have exactly one cell tagged 'parameters', found {len(tagged)}")
source = "# Parameters of this build (injected by workflow/scripts/render_report.py)\n" + "\n".join(
    f"{name} = {value!r}" for name, value in parameters.items())
injected = nbformat.v4.new_code_cell(source, metadata={"tags": ["injected-parameters"]})
notebook.cells.insert(tagged[0] + 1, injected)

NotebookClient(notebook, timeout=300, kernel_name="python3", allow_errors=False,
               resources={"metadata": {"path": str(Path.cwd())}}).execute()

template = Path(inp.template).resolve().parent
exporter = HTMLExporter(extra_template_basedirs=[str(template.parent)], template_name=template.name,
                        exclude_input=True, exclude_input_prompt=True, exclude_output_prompt=True)
html, _ = exporter.from_notebook_node(notebook, resources={"metadata": {"name": "aeroservo reproduction report"}})
adapter.write_text(html, snakemake.output[0])  # noqa: F821
log.info("wrote %s (%d bytes, %d figures embedded)", snakemake.output[0], len(html), html.count("data:image/png;base64"))  # noqa: F821
