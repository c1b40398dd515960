"""Every job leaves a benchmark file, so where a rebuild's time goes is a file (README, Speed)."""
import re
from pathlib import Path

import pytest

RULES = Path(__file__).resolve().parents[1] / "workflow" / "rules"
# verify.smk's rules are the verification gate (owned elsewhere); studies.smk holds target rules only
WITHOUT_JOBS = {"verify.smk", "studies.smk"}


def _rule_blocks(text):
    """``(name, body)`` of every named rule in a Snakemake file."""
    starts = [(m.start(), m.group(1)) for m in re.finditer(r"^rule (\w+):", text, re.M)]
    ends = [s for s, _ in starts[1:]] + [len(text)]
    return [(name, text[start:end]) for (start, name), end in zip(starts, ends)]


@pytest.mark.parametrize("smk", sorted(p.name for p in RULES.glob("*.smk") if p.name not in WITHOUT_JOBS))
def test_every_rule_writes_a_benchmark_named_after_it(smk):
    blocks = _rule_blocks((RULES / smk).read_text())
    for name, body in blocks:
        if not re.search(r"\n    (script|shell|run):", body):
            continue  # a target: it runs no job
        found = re.search(r"\n    benchmark:\n        \"([^\"]+)\"", body)
        assert found, f"{smk}: rule {name} has no benchmark:"
        path = found.group(1)
        # the search keeps its own tree, results/search/
        assert re.fullmatch(rf"(\{{root\}}|results|results/search)/benchmarks/{name}(_.+)?\.tsv", path), (smk, name, path)


def test_each_study_figure_job_writes_a_benchmark_named_after_it():
    # figures.smk defines one rule per study in a loop (`figures_<study>`), not by `rule <name>:`
    text = (RULES / "figures.smk").read_text()
    assert re.search(r"\n        name:\n            f\"figures_\{_study\['name'\]\}\"\n", text)
    assert "\n        benchmark:\n            f\"{_root}/benchmarks/figures_{_study['name']}.tsv\"\n" in text


def test_each_assumption_variants_job_writes_a_benchmark_named_after_it():
    # assumptions.smk defines its variant jobs in a loop (`assumption_variants_<k>of<n>`)
    text = (RULES / "assumptions.smk").read_text()
    name = 'f"assumption_variants_{_part}of{ASSUMPTION_VARIANT_JOBS}'
    assert f"\n        name:\n            {name}\"\n" in text
    assert f"\n        benchmark:\n            {name[:2]}results/benchmarks/{name[2:]}.tsv\"\n" in text


def test_schedule_bound_reads_a_known_timeline(tmp_path):
    """A made-up log: Snakemake (pid 10, 0-10 s) runs a script job (1-5 s, with a child process), a
    shell job (through shell 12: 2-4 s) and a script job (5-9 s); 2 cores."""
    import sys
    sys.path.insert(0, str(Path(__file__).parent / "benchmarks" / "job_cpu"))
    from schedule_bound import read_log, summary

    lines = [("snakemake", 10.0, 0.0, 10, 9, 1), ("a", 4.0, 1.0, 11, 10, 9), ("kernel", 2.0, 2.0, 13, 11, 10),
             ("cli.py", 2.0, 2.0, 14, 12, 10), ("b", 4.0, 5.0, 15, 10, 9)]
    log = tmp_path / "job_cpu.tsv"
    log.write_text("".join(f"{name}\t{{}}\t0\t0\t0\t0\t{wall}\t{start}\t{pid}\t{parent}\t{grand}\n"
                           for name, wall, start, pid, parent, grand in lines))
    s = summary(read_log(log), cores=2)
    assert (s["jobs"], s["startup"], s["tail"], s["busy"]) == (3, 1.0, 1.0, 10.0)
    assert s["idle"] == 2 * 8.0 - 10.0 and s["bound"] == 1.0 + 10.0 / 2 + 1.0
