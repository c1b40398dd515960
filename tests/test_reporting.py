"""aeroservo.tools.reporting: Snakemake's captions, the report page's contents, a study's overrides, the
smaller figure copies."""
import html
import io
import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from docutils.core import publish_parts
from jinja2 import Environment
from matplotlib import image

from aeroservo.tools import reporting

ROOT = Path(__file__).resolve().parents[1]
FIGURES = {f["id"]: f for f in yaml.safe_load((ROOT / "paper" / "figures.yaml").read_text())["figures"]}


def _rendered(rst: str, root="results") -> str:
    """The caption as Snakemake's report shows it: a Jinja template, then docutils' HTML body."""
    text = Environment().from_string(rst).render(snakemake={"wildcards": {"root": root}})
    return publish_parts(text, writer="html", settings_overrides={"report_level": 2, "halt_level": 2})["body"]


def _plain(body: str) -> str:
    """The text of an HTML body, inline markup dropped and whitespace collapsed."""
    return " ".join(html.unescape(re.sub(r"<[^>]+>", " ", re.sub(r"</?(tt|strong|em|span)\b[^>]*>", "", body))).split())


def test_figure_labels_name_the_design_speed():
    assert reporting.figure_label("fig02") == "Fig. 2"
    assert reporting.figure_label("fig06_udes5.5") == "Fig. 6 (U_des = 5.5)"
    with pytest.raises(ValueError, match="not a figure file name"):
        reporting.figure_label("assumption_sweep")


@pytest.mark.parametrize("stem", sorted(FIGURES) + ["fig06_udes5.5"])
def test_every_caption_renders_its_text_literally(stem):
    figure = FIGURES[stem[:5]]
    body = _plain(_rendered(reporting.figure_caption_rst(figure, stem)))  # docutils halts on a warning
    for field in ("title", "caption", "paper"):
        assert " ".join(figure[field].split()) in body, field
    assert "The paper's case." in body


def test_a_study_caption_names_the_study_and_its_files():
    text = reporting.figure_caption_rst(FIGURES["fig06"], "fig06_udes7.0", "heavy", "results/studies/heavy",
                                        "A *heavy* wing_ {{ not jinja }}")
    body = _plain(_rendered(text))
    assert "Study heavy (workflow/studies/heavy.yaml): A *heavy* wing_ {{ not jinja }}" in body
    assert "results/studies/heavy/data/fig06_closed_loop_udes7.0_boundaries.csv" in body
    assert "figures_heavy" in body and "airfoil_boundaries_heavy" in body and "_paper" not in body
    assert "the LQR law designed at U_des = 7.0" in body


def test_a_caption_for_every_study_names_the_jobs_study():
    text = reporting.figure_caption_rst(FIGURES["fig01"], "fig01", any_study=True)
    assert "The paper's case." in _plain(_rendered(text))
    assert "Built for the study whose files are under results/studies/big." in _plain(
        _rendered(text, "results/studies/big"))


PAGE = """<h1 id="top">Report</h1><p>intro</p><nav class="contents" id="contents"></nav>
<h2 id="This-build">This build<a class="anchor-link" href="#This-build">¶</a></h2>
<h2 id="Figures">Figures<a class="anchor-link" href="#Figures">¶</a></h2>
<h3 id="section-fig01">Fig. 1: a &amp; b</h3><h3>no id</h3><h3 id="section-fig02">Fig. 2</h3>
<h4 id="deep">not listed</h4>
<h2 id="Which-one?">Which one?<a class="anchor-link" href="#Which-one?">¶</a></h2>"""


def test_the_contents_link_every_section_and_subsection_after_the_placeholder():
    page = reporting.table_of_contents(PAGE)
    nav = re.search(r'<nav class="contents" id="contents">(.*?)</nav>', page, re.S).group(1)
    assert re.findall(r'href="#([^"]+)">([^<]+)<', nav) == [
        ("This-build", "This build"), ("Figures", "Figures"), ("section-fig01", "Fig. 1: a &amp; b"),
        ("section-fig02", "Fig. 2"), ("Which-one?", "Which one?")]
    assert nav.count("<ul>") == 2  # the figures nested under their section
    assert "top" not in nav and "deep" not in nav and "¶" not in nav
    assert page.replace(re.search(r"<nav.*?</nav>", page, re.S).group(0), "") == PAGE.replace(
        reporting.CONTENTS_PLACEHOLDER, "")


def test_a_page_without_one_placeholder_is_refused():
    with pytest.raises(ValueError, match="exactly once, found 0"):
        reporting.table_of_contents("<h2 id='a'>a</h2>")
    with pytest.raises(ValueError, match="found 2"):
        reporting.table_of_contents(reporting.CONTENTS_PLACEHOLDER * 2)


def test_overrides_are_one_row_per_setting_with_the_papers_value():
    config = {"airfoil": {"mu": 40.0, "a": -0.4}, "closed_loop": {"U_des": [6.0, 5.5], "a_e": {"start": -0.6,
              "stop": 0.2, "num": 81}}, "assumptions": {"lqr_weighting": {"value": "omega_h", "alternatives": []}}}
    overrides = {"airfoil": {"mu": 80.0}, "closed_loop": {"U_des": [6.0], "a_e": {"start": -0.6, "stop": 0.2,
                 "num": 41}}, "assumptions": {"lqr_weighting": {"value": "seconds"}}, "new": {"key": 1}}
    assert reporting.override_rows(overrides, config) == [
        {"setting": "airfoil.mu", "study": "80", "paper": "40"},
        {"setting": "closed_loop.U_des", "study": "[6]", "paper": "[6, 5.5]"},
        {"setting": "closed_loop.a_e", "study": "start = -0.6, stop = 0.2, num = 41",
         "paper": "start = -0.6, stop = 0.2, num = 81"},
        {"setting": "assumptions.lqr_weighting.value", "study": "seconds", "paper": "omega_h"},
        {"setting": "new.key", "study": "1", "paper": "(not set)"}]
    assert reporting.override_rows({}, config) == []


def test_a_downscaled_png_averages_blocks_in_a_palette_and_is_deterministic():
    from PIL import Image

    pixels = np.zeros((5, 7, 4))
    pixels[..., 3] = 1.0
    pixels[:2, :2, 0] = [[1.0, 0.0], [1.0, 0.0]]
    source = io.BytesIO()
    image.imsave(source, pixels, format="png")
    small = reporting.downscaled_png(source.getvalue())
    assert small == reporting.downscaled_png(source.getvalue())
    with Image.open(io.BytesIO(small)) as read:
        assert read.mode == "P" and read.size == (3, 2)
        rgb = np.asarray(read.convert("RGB"))
    assert abs(int(rgb[0, 0, 0]) - 128) <= 1 and tuple(rgb[1, 2]) == (0, 0, 0)
