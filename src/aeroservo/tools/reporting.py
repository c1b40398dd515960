"""What the two reports say around the figures: Snakemake's captions, the page's contents, the studies.

Two reports show this project's figures: the reproduction report (``paper/report.py``, one HTML
page) and Snakemake's own (``snakemake --report report.zip``). This module holds their text, pure
functions of their inputs, so that the workflow only wires files: the caption of a figure in
Snakemake's report (reStructuredText, from ``paper/figures.yaml``), the reproduction report's table
of contents (read from the headings of the exported page), a study's overrides as table rows, and
the smaller copies of the figures the page sets side by side.
"""
from __future__ import annotations

import html
import io
import re
from html.parser import HTMLParser

__all__ = ["CONTENTS_PLACEHOLDER", "downscaled_png", "figure_caption_rst", "figure_label", "override_rows",
           "rst_escape", "table_of_contents"]

# the element the page carries where its table of contents goes (paper/report.py writes it)
CONTENTS_PLACEHOLDER = '<nav class="contents" id="contents"></nav>'
_RST_SPECIAL = re.compile(r"([\\`*_|\[\]<>])")


def rst_escape(text: str) -> str:
    """``text`` as literal reStructuredText: every character docutils could read as markup escaped,
    the whitespace of YAML's folded lines collapsed to single spaces.

    Parameters
    ----------
    text : str
        Plain text (a caption of ``paper/figures.yaml``, a study's description).
    """
    return _RST_SPECIAL.sub(r"\\\1", " ".join(str(text).split()))


def figure_label(stem: str) -> str:
    """The name of a figure file's figure: ``fig06_udes5.5`` -> ``Fig. 6 (U_des = 5.5)``.

    Parameters
    ----------
    stem : str
        The file's name without its extension: ``figNN`` or ``figNN_udes<U>``.

    Raises
    ------
    ValueError
        If ``stem`` is neither.
    """
    match = re.fullmatch(r"fig(\d\d)(?:_udes(.+))?", stem)
    if not match:
        raise ValueError(f"{stem!r} is not a figure file name (figNN or figNN_udes<U>)")
    number, udes = match.groups()
    return f"Fig. {int(number)}" + (f" (U_des = {udes})" if udes else "")


def figure_caption_rst(figure: dict, stem: str, study: str = "paper", root: str = "results",
                       description: str | None = None, any_study: bool = False) -> str:
    """The caption of one figure file in Snakemake's report, as reStructuredText.

    Parameters
    ----------
    figure : dict
        The figure's entry of ``paper/figures.yaml`` (``title``, ``caption``, ``paper``, ``rules``,
        ``src``, ``data``).
    stem : str
        The file's name without ``.png`` (``fig06_udes5.5``: the law designed at U_des = 5.5).
    study, root, description : str
        The study that built it, its results folder and its description (``None`` for the paper).
    any_study : bool
        One caption for the file in every study (a rule with a ``{root}`` wildcard, such as Fig. 1's):
        the study is named from the job's wildcards when Snakemake renders it.

    Returns
    -------
    str
        A Jinja template (Snakemake renders captions with Jinja before docutils reads them) whose
        text is literal but for the study line of ``any_study``.
    """
    udes = stem.partition("_udes")[2]

    def paths(items):
        # figures.yaml names the paper's files and jobs; a study's are under its own folder and name
        named = (str(item).replace("results/", root + "/", 1).replace("_paper", "_" + study) for item in items)
        return ", ".join(f"``{re.sub(r'_udes[^_]+_', f'_udes{udes}_', item) if udes else item}``" for item in named)

    whose = ("" if any_study else "The paper's case." if description is None
             else f"Study ``{study}`` (``workflow/studies/{study}.yaml``): {rst_escape(description)}")
    lines = [f"**{rst_escape(figure_label(stem))}: {rst_escape(figure['title'])}.** {whose}", "",
             rst_escape(figure["caption"]), ""]
    if udes:
        lines += [rst_escape(f"This file: the LQR law designed at U_des = {udes}."), ""]
    lines += [f"*What the paper says about its figure:* {rst_escape(figure['paper'])}", "",
              f"Made by the rules {paths(figure['rules'])}, the functions {paths(figure['src'])}, "
              f"from {paths(figure['data'])}."]
    text = "{% raw %}\n" + "\n".join(lines) + "\n{% endraw %}\n"
    if any_study:
        text += ('\n{% if snakemake.wildcards.root == "results" %}The paper\'s case.{% else %}Built for the study '
                 "whose files are under ``{{ snakemake.wildcards.root }}``.{% endif %}\n")
    return text


class _Headings(HTMLParser):
    """The ``(level, id, text)`` of every ``<h2>``/``<h3>`` with an id after the contents placeholder."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.found, self.after_placeholder, self._open, self._skip = [], False, None, 0

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "nav" and attrs.get("id") == "contents":
            self.after_placeholder = True
        elif tag in ("h2", "h3") and attrs.get("id") and self.after_placeholder:
            self._open = [int(tag[1]), attrs["id"], ""]
        elif tag == "a" and self._open and "anchor-link" in (attrs.get("class") or ""):
            self._skip += 1  # nbconvert's pilcrow link inside a markdown heading

    def handle_endtag(self, tag):
        if tag == "a" and self._skip:
            self._skip -= 1
        elif self._open and tag == f"h{self._open[0]}":
            self.found.append((self._open[0], self._open[1], " ".join(self._open[2].split())))
            self._open = None

    def handle_data(self, data):
        if self._open and not self._skip:
            self._open[2] += data


def table_of_contents(page: str) -> str:
    """``page`` with its contents placeholder (:data:`CONTENTS_PLACEHOLDER`) filled: a link to every
    section (``<h2>`` with an id) after it, and under each its subsections (``<h3>`` with an id).

    The links are taken from the exported page itself, so they name the ids its headings carry.

    Parameters
    ----------
    page : str
        The exported HTML page.

    Raises
    ------
    ValueError
        If the page has no placeholder, or more than one.
    """
    if page.count(CONTENTS_PLACEHOLDER) != 1:
        raise ValueError(f"the page must hold its contents placeholder {CONTENTS_PLACEHOLDER!r} exactly once, "
                         f"found {page.count(CONTENTS_PLACEHOLDER)}")
    parser = _Headings()
    parser.feed(page)
    items, sub = [], []
    for level, ident, text in parser.found:
        link = f'<a href="#{html.escape(ident)}">{html.escape(text)}</a>'
        if level == 3 and items:
            sub.append(f"<li>{link}</li>")
            continue
        if sub:
            items[-1] = items[-1].replace("</li>", "<ul>" + "".join(sub) + "</ul></li>")
            sub = []
        items.append(f"<li>{link}</li>")
    if sub:
        items[-1] = items[-1].replace("</li>", "<ul>" + "".join(sub) + "</ul></li>")
    nav = '<nav class="contents" id="contents"><b>Contents</b><ul>' + "".join(items) + "</ul></nav>"
    return page.replace(CONTENTS_PLACEHOLDER, nav)


def _leaves(node, prefix=""):
    """``(dotted key, value)`` of every setting in a nested override; a grid (``start``, ``stop``,
    ``num``) is one setting."""
    if isinstance(node, dict) and not (prefix and set(node) <= {"start", "stop", "num"}):
        for key, value in node.items():
            yield from _leaves(value, f"{prefix}.{key}" if prefix else str(key))
    else:
        yield prefix, node


def _text(value) -> str:
    if isinstance(value, dict):
        return ", ".join(f"{key} = {_text(item)}" for key, item in value.items())
    if isinstance(value, list):
        return "[" + ", ".join(_text(item) for item in value) + "]"
    return "(not set)" if value is None else f"{value:g}" if isinstance(value, float) else str(value)


def override_rows(overrides: dict, config: dict) -> list[dict]:
    """A study's overrides as rows ``{"setting", "study", "paper"}``: each setting it changes
    (dotted key; a grid such as ``{start, stop, num}`` is one setting) with its value in the study
    and in the paper's configuration ``config``, as text.

    Parameters
    ----------
    overrides : dict
        The study's ``overrides`` (nested, as in its YAML file).
    config : dict
        The paper's validated configuration (a setting it lacks reads "(not set)").
    """
    rows = []
    for key, value in _leaves(overrides or {}):
        paper = config
        for part in key.split("."):
            paper = paper.get(part) if isinstance(paper, dict) else None
        rows.append({"setting": key, "study": _text(value), "paper": _text(paper)})
    return rows


def downscaled_png(png: bytes, factor: int = 2, colours: int = 256) -> bytes:
    """The PNG image ``png`` ``factor`` times smaller each way, in a palette of ``colours`` colours,
    as PNG bytes: a copy to show beside another at half the page's width, about a fifth of the
    original's bytes. Deterministic: the same input gives the same bytes (no metadata is written).

    The image is flattened onto white (the figures are opaque), reduced by averaging each whole
    block of factor x factor pixels (Pillow's ``reduce``; a last partial row or column is dropped),
    and quantised by median cut without dithering.

    Parameters
    ----------
    png : bytes
        The PNG file's bytes.
    factor : int
        How many times smaller each way.
    colours : int
        The palette's size (at most 256).
    """
    from PIL import Image

    with Image.open(io.BytesIO(png)) as source:
        rgba = source.convert("RGBA")
    white = Image.new("RGBA", rgba.size, (255, 255, 255, 255))
    width, height = (rgba.width // factor) * factor, (rgba.height // factor) * factor  # whole blocks only
    small = Image.alpha_composite(white, rgba).convert("RGB").crop((0, 0, width, height)).reduce(factor)
    out = io.BytesIO()
    small.quantize(colours, method=Image.Quantize.MEDIANCUT, dither=Image.Dither.NONE).save(out, format="png",
                                                                                              optimize=True)
    return out.getvalue()
