"""paper/model.md is the one derivation the repository cites: its table, sections and registry stay true."""
import importlib
import os
import re
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
MODEL_MD = ROOT / "paper" / "model.md"
FIGURES_YAML = ROOT / "paper" / "figures.yaml"
CONFIG = ROOT / "workflow" / "config" / "config.yaml"
REPORT = ROOT / "results" / "report" / "report.html"
# Where citations live: code, configuration, tests, the paper's tables and the READMEs.
CITING = [ROOT / "src", ROOT / "workflow", ROOT / "tests", ROOT / "paper", ROOT / "README.md", ROOT / "Snakefile"]
SUFFIXES = {".py", ".smk", ".yaml", ".yml", ".csv", ".md", ".j2", ""}
# Citations of notes that are not in the repository (a user cannot follow them).
# (the pattern is assembled from parts so that this file does not itself read as such a citation)
_NOTES, _SHARED = "notes", "shared"
OUTSIDE = re.compile(rf"{_NOTES}\s*§|{_NOTES},? sections?\s*\d|{_NOTES}/model\.md|{_SHARED}/{_NOTES}|\.\./{_SHARED}",
                     re.I)
CITATION = re.compile(r"paper/model\.md`*\s+§(\d+(?:\.\d+)?)")


def _text_files():
    for base in CITING:
        paths = [base] if base.is_file() else sorted(p for p in base.rglob("*") if p.is_file())
        for path in paths:
            if path.suffix in SUFFIXES and "__pycache__" not in path.parts:
                yield path


def _sections() -> set[str]:
    """Section numbers of model.md headings, e.g. {"1", ..., "16", "16.1", ...}."""
    return set(re.findall(r"^#{2,3} §(\d+(?:\.\d+)?)\b", MODEL_MD.read_text(), flags=re.M))


def equation_table() -> list[dict]:
    """Rows of model.md's equation -> function table (between its two marker comments)."""
    text = MODEL_MD.read_text()
    body = text.split("<!-- equation-table:start -->", 1)[1].split("<!-- equation-table:end -->", 1)[0]
    lines = [line for line in body.strip().splitlines() if line.startswith("|")]
    header = [cell.strip() for cell in lines[0].strip("|").split("|")]
    return [dict(zip(header, (cell.strip() for cell in line.strip("|").split("|")))) for line in lines[2:]]


def _resolve(dotted: str):
    """Import the longest module prefix of ``dotted`` and follow the remaining attributes."""
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ModuleNotFoundError:
            continue
        for name in parts[cut:]:
            obj = getattr(obj, name)
        return obj
    raise ModuleNotFoundError(dotted)


def test_every_function_of_the_equation_table_exists():
    rows = equation_table()
    assert len(rows) >= 15
    for row in rows:
        names = re.findall(r"`([\w.]+)`", row["functions"])
        assert names, row
        for dotted in names:
            assert dotted.startswith("aeroservo."), dotted
            _resolve(dotted)  # raises AttributeError / ModuleNotFoundError naming it


def test_the_table_names_each_equation_of_the_paper():
    cited = set()
    for row in equation_table():
        for lo, hi in re.findall(r"(\d+)(?:[–-](\d+))?", row["paper"]) if row["paper"].startswith("Eq") else []:
            cited.update(range(int(lo), int(hi or lo) + 1))
    assert set(range(1, 24)) <= cited, sorted(set(range(1, 24)) - cited)


def test_every_assumption_has_its_section_with_the_configured_confidence():
    assumptions = yaml.safe_load(CONFIG.read_text())["assumptions"]
    text = MODEL_MD.read_text()
    for name, entry in assumptions.items():
        match = re.search(rf"^### §16\.\d+ `{re.escape(name)}`\n(.*?)(?=^#)", text, flags=re.M | re.S)
        assert match, f"paper/model.md has no §16 subsection for assumption {name}"
        confidence = re.search(r"Confidence: (\w+)\.", match.group(1))
        assert confidence and confidence.group(1) == entry["confidence"], name


def test_no_citation_points_outside_the_repository():
    found = []
    for path in _text_files():
        if path == Path(__file__).resolve():
            continue
        for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            if OUTSIDE.search(line):
                found.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()[:100]}")
    assert not found, "cite paper/model.md §N instead:\n" + "\n".join(found)


def test_every_model_md_citation_names_an_existing_section():
    sections = _sections()
    assert {str(n) for n in range(1, 20)} <= sections
    bad = []
    for path in _text_files():
        for number in CITATION.findall(path.read_text(errors="replace")):
            if number not in sections:
                bad.append(f"{path.relative_to(ROOT)}: §{number}")
    own = re.findall(r"§(\d+(?:\.\d+)?)", MODEL_MD.read_text())
    bad += [f"paper/model.md: §{number}" for number in own if number not in sections]
    assert not bad, bad


def test_the_report_links_to_the_model_and_shows_its_table():
    if not REPORT.exists():
        if os.environ.get("CI"):
            pytest.fail("CI runs the pipeline before the tests, but results/report/report.html is missing")
        pytest.skip("needs a built report: run `.venv/bin/snakemake -j2` first")
    page = REPORT.read_text()
    assert 'href="../../paper/model.md"' in page
    for row in equation_table():
        for dotted in re.findall(r"`([\w.]+)`", row["functions"]):
            assert dotted in page, dotted


def _config_numbers(node) -> set[float]:
    """Every number in the configuration: values, and numbers inside strings such as "8-9"."""
    if isinstance(node, dict):
        return set().union(*(_config_numbers(k) | _config_numbers(v) for k, v in node.items()))
    if isinstance(node, list):
        return set().union(set(), *(_config_numbers(v) for v in node))
    if isinstance(node, (int, float)) and not isinstance(node, bool):
        return {abs(float(node))}
    if isinstance(node, str):
        return {float(n) for n in re.findall(r"\d+(?:\.\d+)?", node)}
    return set()


def test_figure_captions_quote_only_configured_numbers():
    """A caption describes the project's figure; a result quoted there would go stale unseen."""
    allowed = _config_numbers(yaml.safe_load(CONFIG.read_text()))
    for figure in yaml.safe_load(FIGURES_YAML.read_text())["figures"]:
        caption = figure["caption"].replace("log₁₀", "")
        stray = [n for n in re.findall(r"\d+(?:\.\d+)?", caption) if float(n) not in allowed]
        assert not stray, f"{figure['id']} caption quotes {stray}, which the configuration does not set"


def test_the_readme_states_the_committed_search_answer():
    """The README's one-line answer of the reconstruction search follows the committed summary."""
    summary = (ROOT / "results" / "reference" / "search" / "summary.csv").read_text()
    adopt = re.search(r"^verdict,adopt,(\d)", summary, flags=re.M)
    assert adopt, "results/reference/search/summary.csv has no verdict,adopt row"
    says_stay = "**the defaults stay.**" in (ROOT / "README.md").read_text()
    assert says_stay == (adopt.group(1) == "0"), "README and the committed search summary disagree"


README = ROOT / "README.md"
README_LIMIT_BYTES = 12_000  # a quick start a newcomer reads in ten minutes; reference goes to workflow/README.md
# A citation of a README section, e.g. (README, "Verify a rebuild") or `workflow/README.md`, "Speed".
README_SECTION = re.compile(r"(workflow/)?README(?:\.md)?`?, [\"']([^\"']+)[\"']")


def test_the_readme_stays_a_quick_start():
    size = len(README.read_bytes())
    assert size < README_LIMIT_BYTES, (f"README.md is {size} bytes (limit {README_LIMIT_BYTES}): move reference "
                                       "detail to workflow/README.md or paper/model.md and link to it")


def test_every_cited_readme_section_exists():
    """A moved README section must take its citations (code, CI, docs) with it."""
    sources = list(_text_files()) + [ROOT / ".ci" / "run"]
    bad = []
    for path in sources:
        for workflow, name in README_SECTION.findall(path.read_text(errors="replace")):
            target = ROOT / "workflow" / "README.md" if workflow else README
            text = target.read_text()
            if not re.search(rf"^#+ {re.escape(name)}$|^{re.escape(name)}:$", text, flags=re.M):
                bad.append(f"{path.relative_to(ROOT)} cites {target.relative_to(ROOT)}, {name!r}")
    assert not bad, "no such heading (or 'name:' line):\n" + "\n".join(bad)
