"""The claims table, the figure metadata, provenance sidecars and the reproduction report."""
import base64
import hashlib
import importlib
import json
import os
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path
from types import SimpleNamespace

import pandas as pd
import pytest
import yaml

from aeroservo.workflow import adapter
from aeroservo.pipeline.cases import Case
from aeroservo.paper import claims

ROOT = Path(__file__).resolve().parents[1]
PAPER_CLAIMS = ROOT / "paper" / "claims.csv"
RECORDED_CLAIMS = ROOT / "paper" / "claims_recorded.csv"
FIGURES_YAML = ROOT / "paper" / "figures.yaml"
REPORT = ROOT / "results" / "report" / "report.html"
from browser import dump_dom, require_chromium  # noqa: E402 (tests/)
IN_CI = bool(os.environ.get("CI"))
CONTEXT = claims.claim_context(Case.from_config(yaml.safe_load((ROOT / "workflow" / "config" / "config.yaml").read_text())))


def _require(path: Path):
    if not path.exists():
        if IN_CI:
            pytest.fail(f"CI runs the pipeline before the tests, but {path.relative_to(ROOT)} is missing")
        pytest.skip(f"needs a built pipeline ({path.relative_to(ROOT)} missing): run `.venv/bin/snakemake -j2` first")


def _paper_claims():
    return pd.read_csv(PAPER_CLAIMS, dtype=str, keep_default_na=False)


def _recorded():
    return pd.read_csv(RECORDED_CLAIMS, dtype=str, keep_default_na=False)


def _figures():
    return yaml.safe_load(FIGURES_YAML.read_text())["figures"]


def _data():
    directory = ROOT / "results" / "data"
    paths = {table: Path(adapter.data_path(directory.parent, table)) for table in claims.source_tables()}
    return {table: pd.read_csv(path, float_precision="round_trip") for table, path in paths.items() if path.exists()}


# --- claims -------------------------------------------------------------------------------------

def test_claims_tables_match_the_records():
    """paper/claims.csv holds the paper's words and the ids, paper/claims_recorded.csv the project's
    notes in prose; the records in aeroservo.paper.claims hold the checks."""
    table, recorded = _paper_claims(), _recorded()
    assert tuple(table.columns) == claims.CLAIM_TABLE_COLUMNS
    assert tuple(recorded.columns) == claims.RECORDED_COLUMNS
    assert len(table) == len(claims.CLAIMS) and set(table["id"]) == set(claims.CLAIMS)
    assert list(recorded["id"]) == list(table["id"])
    assert (table["statement"].str.strip() != "").all() and (table["paper_value"].str.strip() != "").all()
    assert set(recorded["verdict"]) <= set(claims.VERDICTS) and (recorded["explanation"].str.strip() != "").all()
    result = claims.evaluate_claims(table, {}, CONTEXT, recorded)  # raises on a figure or source_file mismatch
    assert list(result.columns) == list(claims.RESULT_COLUMNS)


def test_without_data_every_claim_is_pending_and_names_its_files():
    result = claims.evaluate_claims(_paper_claims(), {}, CONTEXT, _recorded())
    assert (result["verdict"] == "pending").all()
    for row in result.itertuples():
        assert all(table in row.evidence for table in claims.named_tables(row.source_file))


def test_a_source_file_names_tables_by_their_stems():
    assert claims.named_tables("fig03_cost.csv; fig06_closed_loop_udes6.0_crossings.csv") == [
        "fig03_cost", "fig06_closed_loop_udes6.0_crossings"]
    recorded = _recorded()
    recorded.loc[0, "source_file"] = "fig02_boundaries.csv"
    with pytest.raises(ValueError, match=f"claim {recorded.loc[0, 'id']}: source_file"):
        claims.evaluate_claims(_paper_claims(), {}, CONTEXT, recorded)


def test_a_figure_other_than_the_records_or_a_missing_row_is_refused():
    table, recorded = _paper_claims(), _recorded()
    table.loc[0, "figure"] = "fig13"
    with pytest.raises(ValueError, match=f"claim {table.loc[0, 'id']}: figure"):
        claims.evaluate_claims(table, {}, CONTEXT, recorded)
    with pytest.raises(ValueError, match="lacks column"):
        claims.evaluate_claims(table.drop(columns="paper_value"), {}, CONTEXT, recorded)
    with pytest.raises(ValueError, match="one row per id"):
        claims.evaluate_claims(_paper_claims(), {}, CONTEXT, recorded.iloc[1:])


def test_a_missing_history_makes_only_its_claims_pending():
    data = _data()
    missing = [name for name in claims.source_tables() if name not in data]
    if missing:
        _require(Path(adapter.data_path(ROOT / "results", missing[0])))
    data.pop("fig07_airfoil_history")
    result = claims.evaluate_claims(_paper_claims(), data, CONTEXT, _recorded()).set_index("id")
    needs = {cid for cid, c in claims.CLAIMS.items() if "fig07_airfoil_history" in c.sources}
    assert (result.loc[sorted(needs), "verdict"] == "pending").all()
    assert (result.drop(index=sorted(needs))["verdict"] != "pending").all()


def test_a_check_reports_the_table_it_cannot_read():
    broken = {name: pd.DataFrame({"x": [1.0]}) for name in claims.source_tables()}
    with pytest.raises(ValueError, match="claim fig02_bff_suppressed"):
        claims.check_claim("fig02_bff_suppressed", broken, CONTEXT)


def test_a_synthetic_history_gets_the_paper_verdicts():
    """A made-up airfoil history that follows the paper's narrative is judged reproduced."""
    cycles = list(range(12))
    a_e = [-0.4, -0.38, -0.36, -0.34, -0.32, -0.30, -0.31, -0.29, -0.25, -0.22, -0.20, -0.189]
    objective = [7, 7, 7, 8, 8, 7, 7, 9, 9, 9, 9, 9]
    history = pd.DataFrame({"cycle": cycles, "a_e": a_e, "U_des": [6.0, 5.8] + [5.9] * 9 + [6.02],
                            "objective_U [-]": objective, "F_s(U=9) [-]": [0.5] * 12})
    data = {"fig07_airfoil_history": history}
    verdicts = {cid: claims.check_claim(cid, data, CONTEXT).verdict
                for cid in ("fig07_initial_objective", "fig07_first_step", "fig07_second_flutter_mode",
                            "fig07_stable_7_8_by_cycle_7", "fig07_9_unreachable", "fig07_stopped_cycle_11",
                            "fig07_final_a_e", "fig07_final_udes")}
    assert set(verdicts.values()) == {"reproduced"}, verdicts


def test_computed_verdicts_are_the_recorded_ones():
    """paper/claims_recorded.csv's explanations were written for these verdicts: a change needs a look."""
    path = ROOT / "results" / "claims.csv"
    _require(path)
    result = pd.read_csv(path, dtype=str, keep_default_na=False)
    changed = result[result["verdict"] != result["recorded_verdict"]]
    assert changed.empty, ("verdicts differ from paper/claims_recorded.csv; update its project_value, verdict "
                           "and explanation by hand:\n" + changed[["id", "recorded_verdict", "verdict",
                                                               "project_value"]].to_string())


# --- figure metadata ----------------------------------------------------------------------------

def test_figures_yaml_covers_figures_1_to_13_and_every_claim():
    figures = _figures()
    assert [f["id"] for f in figures] == [f"fig{n:02d}" for n in range(1, 14)]
    for f in figures:
        assert {"title", "images", "caption", "paper", "claims", "rules", "src", "data", "not_built"} <= set(f), f["id"]
        for cid in f["claims"]:
            assert claims.CLAIMS[cid].figure == f["id"], cid
    listed = [cid for f in figures for cid in f["claims"]]
    assert sorted(listed) == sorted(claims.CLAIMS)


def test_figures_yaml_names_existing_src_functions_and_rules():
    figures = _figures()
    for f in figures:
        for dotted in f["src"]:
            module, name = dotted.rsplit(".", 1)
            assert hasattr(importlib.import_module(module), name), dotted
    listed = subprocess.run([sys.executable, "-m", "snakemake", "--list-rules"], cwd=ROOT, capture_output=True,
                            text=True)
    assert listed.returncode == 0, listed.stderr
    rules = set(listed.stdout.split())
    missing = sorted({r for f in figures for r in f["rules"]} - rules)
    assert not missing, f"figures.yaml names rules the workflow does not have: {missing}"


# --- provenance ---------------------------------------------------------------------------------

def _fake_job(tmp_path):
    (tmp_path / "in.csv").write_text("a\n1\n")
    return SimpleNamespace(rule="demo", wildcards=SimpleNamespace(items=lambda: [("udes", "6.0")]),
                           params=SimpleNamespace(items=lambda: [("grid", {"num": 3, "stop": float("inf")})]),
                           input=[str(tmp_path / "in.csv")], output=["results/data/out.csv"], log=["results/logs/x.log"],
                           config={"airfoil": {"mu": 40.0}})


def test_provenance_without_git_says_unknown_and_is_deterministic(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # no .git here (and no environment.lock): a source archive
    job = _fake_job(tmp_path)
    path = adapter.write_provenance(job)
    assert path == Path("results/provenance/demo_udes6.0.json")
    first = path.read_bytes()
    record = json.loads(first)
    assert record["commit"] == "unknown" and record["dirty"] == "unknown"
    assert record["environment_lock_sha256"] == "unknown"
    assert record["inputs"] == [{"path": job.input[0], "sha256": hashlib.sha256(b"a\n1\n").hexdigest()}]
    assert record["params"]["grid"]["num"] == 3 and record["outputs"] == job.output
    assert record["config"] == {"airfoil": {"mu": 40.0}}
    assert adapter.write_provenance(job).read_bytes() == first
    assert not re.search(rb"\d{4}-\d\d-\d\d", first), "no timestamps in provenance"


def test_provenance_in_this_repository_names_its_commit():
    state = adapter.git_state(ROOT)
    if state["commit"] == "unknown":
        pytest.skip("not a git checkout")
    assert re.fullmatch(r"[0-9a-f]{40}", state["commit"]) and state["dirty"] in (True, False)


def test_built_rules_leave_provenance_sidecars():
    directory = ROOT / "results" / "provenance"
    _require(directory)
    records = {p.name: json.loads(p.read_text()) for p in directory.glob("*.json")}
    assert {"aircraft_open_loop_boundaries.json", "claims.json", "report.json"} <= set(records)
    for name, record in records.items():
        assert {"rule", "commit", "dirty", "environment_lock_sha256", "config", "params", "inputs", "outputs"} <= set(record), name


# --- the report ---------------------------------------------------------------------------------

def _expected_images():
    return [p for f in _figures() for p in f["images"] if (ROOT / p).exists()]


def _embedded_figures(page: str) -> dict[str, str]:
    """id -> base64 payload of every <img class="figure"> (attribute order is the exporter's business)."""
    found = {}

    class Images(HTMLParser):
        def handle_starttag(self, tag, attrs):
            a = dict(attrs)
            if tag == "img" and a.get("class") == "figure" and a.get("src", "").startswith("data:image/png;base64,"):
                found[a["id"]] = a["src"].split(",", 1)[1]

    Images().feed(page)
    return found


def test_report_is_self_contained_and_embeds_every_built_figure():
    _require(REPORT)
    page = REPORT.read_text()
    assert not re.search(r"<script[^>]*\bsrc=", page), "the page loads a script"
    assert not re.search(r"""<(?:link|img)[^>]+(?:href|src)=["']https?:""", page), "the page fetches a resource"
    embedded = _embedded_figures(page)
    for path in _expected_images():
        stem = Path(path).stem
        assert stem in embedded, f"{path} is not in the report"
        assert base64.b64decode(embedded[stem]) == (ROOT / path).read_bytes(), f"{path} differs from its embedding"
    for f in _figures():
        assert f"Fig. {int(f['id'][3:])}: " in page
    commit = adapter.git_state(ROOT)["commit"]
    assert (commit[:12] in page) or ("unknown" in page)


def test_report_renders_in_headless_chromium_with_every_figure_decoded(tmp_path):
    _require(REPORT)
    require_chromium()
    probe = tmp_path / "report.html"
    shutil.copy(REPORT, probe)
    with probe.open("a") as page:  # on load, list every image with its decoded size
        page.write("""<script>window.addEventListener("load", function () {
  var lines = []; for (var img of document.images) {
    lines.push(img.id + " " + (img.complete ? img.naturalWidth + "x" + img.naturalHeight : "incomplete")); }
  var pre = document.createElement("pre"); pre.id = "image-check"; pre.textContent = lines.join("\\n");
  document.body.appendChild(pre); });</script>\n""")
    dom = dump_dom(probe, tmp_path / "profile")
    check = re.search(r'<pre id="image-check">(.*?)</pre>', dom, re.S)
    assert check, "the page did not finish loading in chromium"
    sizes = dict(line.split(" ", 1) for line in check.group(1).strip().splitlines())
    for path in _expected_images():
        stem = Path(path).stem
        assert stem in sizes, f"{stem} missing from the rendered page"
        width, _, height = sizes[stem].partition("x")
        assert sizes[stem] != "incomplete" and int(width) > 0 and int(height) > 0, f"{stem} does not decode"
