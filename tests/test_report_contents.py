"""The reproduction report's table of contents and its Studies section, in the page as built and in
a real browser (headless chromium, as tests/test_report.py)."""
import os
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
REPORT = ROOT / "results" / "report" / "report.html"
from browser import dump_dom, require_chromium  # noqa: E402 (tests/)
IN_CI = bool(os.environ.get("CI"))


def _page() -> str:
    if not REPORT.exists():
        if IN_CI:
            pytest.fail("CI runs the pipeline before the tests, but results/report/report.html is missing")
        pytest.skip("needs a built pipeline (results/report/report.html missing): run `.venv/bin/snakemake -j2` first")
    return REPORT.read_text(encoding="utf-8")


class _Page(HTMLParser):
    """Every element id, the contents' links, the headings' ids and the thumbnails' ids and links."""

    def __init__(self):
        super().__init__()
        self.ids, self.links, self.headings, self.thumbnails = set(), [], [], {}
        self._nav, self._href = 0, None

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if a.get("id"):
            self.ids.add(a["id"])
        if tag == "nav" and a.get("id") == "contents":
            self._nav += 1
        elif tag == "a" and self._nav:
            self.links.append(a["href"])
        elif tag in ("h2", "h3") and a.get("id"):
            self.headings.append(a["id"])
        elif tag == "a":
            self._href = a.get("href")
        elif tag == "img" and a.get("class") == "thumbnail":
            self.thumbnails[a["id"]] = self._href

    def handle_endtag(self, tag):
        if tag == "nav" and self._nav:
            self._nav -= 1
        elif tag == "a":
            self._href = None


def _parsed(page: str) -> _Page:
    parsed = _Page()
    parsed.feed(page)
    return parsed


def _studies() -> dict:
    return {path.stem: yaml.safe_load(path.read_text()) for path in sorted((ROOT / "workflow" / "studies").glob("*.y*ml"))}


def test_the_contents_link_every_section_figure_and_study():
    page = _page()
    parsed = _parsed(page)
    assert page.index('id="contents"') < page.index('id="This-build"'), "the contents are not near the top"
    targets = [link[1:] for link in parsed.links]
    assert all(link.startswith("#") for link in parsed.links), parsed.links
    assert targets == parsed.headings[: len(targets)] and set(targets) == set(parsed.headings), (
        "the contents do not list every section with an id, in the page's order")
    figures = [f["id"] for f in yaml.safe_load((ROOT / "paper" / "figures.yaml").read_text())["figures"]]
    expected = {"This-build", "Figures", "Studies", "How-the-pipeline-is-built"}
    expected |= {f"section-{fig}" for fig in figures} | {f"study-{name}" for name in _studies()}
    assert expected <= set(targets), sorted(expected - set(targets))
    assert set(targets) <= parsed.ids


def test_every_study_is_shown_with_its_overrides_and_figures_beside_the_papers():
    page = _page()
    parsed = _parsed(page)
    studies = _studies()
    assert studies, "no study to show"
    section = page[page.index('id="Studies"'):]
    for name, study in studies.items():
        part = section[section.index(f'id="study-{name}"'):]
        part = part[:part.find('<h3 id="study-', 10)] if '<h3 id="study-' in part[10:] else part[:part.index("<h2")]
        assert " ".join(study["description"].split()) in " ".join(part.split()), name
        for top in study.get("overrides", {}):
            assert f"<td>{top}." in part, f"{name}: override {top} is not in its table"
        shown = sorted(Path(p).stem for p in (ROOT / "results" / "studies" / name / "figures").glob("*.png"))
        assert shown, name
        for stem in shown:
            if stem == "fig06" and any(s.startswith("fig06_udes") for s in shown):
                continue  # a copy of the first design speed's
            assert parsed.thumbnails.get(f"study-{name}-{stem}") == f"../studies/{name}/figures/{stem}.png", stem
            assert parsed.thumbnails.get(f"paper-{name}-{stem}") == f"#section-{stem[:5]}", stem


def test_the_report_stays_small():
    """Figures are embedded; the studies' are half-size palette copies (aeroservo.tools.reporting)."""
    _page()
    size = REPORT.stat().st_size
    assert size < 5_000_000, f"results/report/report.html is {size / 1e6:.1f} MB"


def test_the_contents_links_and_the_study_figures_work_in_chromium(tmp_path):
    _page()
    require_chromium()
    probe = tmp_path / "report.html"
    shutil.copy(REPORT, probe)
    with probe.open("a") as page:  # on load: where each contents link leads, and each thumbnail's size
        page.write("""<script>window.addEventListener("load", function () {
  var lines = [];
  for (var a of document.querySelectorAll("nav#contents a")) {
    var target = document.getElementById(decodeURIComponent(a.hash.slice(1)));
    lines.push("link " + a.getAttribute("href") + " " + (target ? target.tagName : "missing")); }
  for (var img of document.querySelectorAll("img.thumbnail")) {
    lines.push("image " + img.id + " " + (img.complete ? img.naturalWidth + "x" + img.naturalHeight : "incomplete")); }
  var pre = document.createElement("pre"); pre.id = "contents-check"; pre.textContent = lines.join("\\n");
  document.body.appendChild(pre); });</script>\n""")
    dom = dump_dom(probe, tmp_path / "profile")
    check = re.search(r'<pre id="contents-check">(.*?)</pre>', dom, re.S)
    assert check, "the page did not finish loading in chromium"
    lines = [line.split(" ") for line in check.group(1).strip().splitlines()]
    links = {href: tag for kind, href, tag in lines if kind == "link"}
    assert len(links) > 20 and all(tag in ("H2", "H3") for tag in links.values()), links
    images = {ident: size for kind, ident, size in lines if kind == "image"}
    assert images and all(re.fullmatch(r"[1-9]\d*x[1-9]\d*", size) for size in images.values()), images


def test_a_new_study_is_an_input_of_the_report_without_code_changes(tmp_path):
    """A study file is all it takes: the report waits for its figures (and so shows them)."""
    for name in ("Snakefile", "workflow", "src", "paper", "environment.lock", "results/reference"):
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (shutil.copytree if (ROOT / name).is_dir() else shutil.copy)(ROOT / name, tmp_path / name)
    study = {"description": "my own airfoil study at mass ratio 60", "base": "airfoil", "products": ["cost_grid"],
             "overrides": {"airfoil": {"mu": 60.0}}}
    (tmp_path / "workflow" / "studies" / "mine.yaml").write_text(yaml.safe_dump(study))
    done = subprocess.run([sys.executable, "-m", "snakemake", "-n", "results/report/report.html"], cwd=tmp_path,
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    report_job = done.stdout[done.stdout.index("rule report:"):]
    inputs = report_job[report_job.index("input:"):].splitlines()[0]
    assert "results/studies/mine/figures/fig05.png" in inputs and "workflow/studies/mine.yaml" in inputs
    assert "rule figures_mine:" in done.stdout
