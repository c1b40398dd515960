"""Adapter: the pipeline's rule graph (``snakemake --rulegraph``) as an edge list and a picture."""
import subprocess
import sys

import pandas as pd

from aeroservo.workflow import adapter
from aeroservo.tools.rulegraph import edges_from_dot, rule_graph_plot

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
# the graph of every rule the default target needs, whatever is built already (--forceall);
# --nolock: this read-only planning run happens inside the running build
command = [sys.executable, "-m", "snakemake", "--rulegraph", "--forceall", "--nolock", "--quiet", "all"]
done = subprocess.run(command, capture_output=True, text=True, timeout=600)
log.info("%s -> exit %d\n%s", " ".join(command), done.returncode, done.stderr)
if done.returncode != 0:  # its stderr in the message too: a build's output keeps it when the log is rewritten
    raise RuntimeError(f"`snakemake --rulegraph` failed (exit {done.returncode}); see {snakemake.log[0]}; "  # noqa: F821
                       f"its last output:\n{done.stderr[-3000:]}")
edges = edges_from_dot(done.stdout)
adapter.write_csv(pd.DataFrame(edges, columns=["upstream", "downstream"]), snakemake.output.edges)  # noqa: F821
# the default target `all` needs every figure: its edges would only add clutter
drawn = [(a, b) for a, b in edges if "all" not in (a, b)]
fig = rule_graph_plot(drawn, title="The pipeline's rules (snakemake --rulegraph; target `all` not drawn)")
adapter.save_figure(fig, snakemake.output.png, snakemake.output.pdf, dpi=110)  # noqa: F821
log.info("%d rules, %d edges (%d drawn)", len({n for e in edges for n in e}), len(edges), len(drawn))
