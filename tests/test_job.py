"""aeroservo.workflow.job: how a rule's adapter script gets its ``snakemake`` object."""
import json

from aeroservo.workflow import job


class _Wildcards(dict):
    def items(self):
        return super().items()


def _job_file(config, inputs=None, **params):
    return job.job_params("fig07", job.to_json(config, "config"), **params)["job"](
        _Wildcards(root="paper"), inputs or {"table": "t.csv"}, {"png": "f.png"}, 1)


def test_a_job_is_a_short_command_naming_files_by_their_content(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    config = {"grid": list(range(5000)), "name": "a run"}  # tens of kB, as the pipeline's
    path = _job_file(config, title="Fig. 7")
    # what Snakemake prints with -p or for a failed job: one short line
    assert len(f"/some/venv/bin/python -m aeroservo.workflow.job {path} results/logs/fig07.log") < 200
    described = json.loads((tmp_path / path).read_text())
    assert json.loads((tmp_path / described["config_file"]).read_text()) == config
    assert _job_file(config, title="Fig. 7") == path  # the same job, the same file
    assert _job_file(config, title="Fig. 8") != path
    assert json.loads((tmp_path / _job_file({**config, "name": "b"})).read_text())["config_file"] \
        != described["config_file"]
    snakemake = job.Job(described, ["results/logs/fig07.log"])
    assert snakemake.config == config and snakemake.params.title == "Fig. 7" and snakemake.wildcards.root == "paper"
    assert snakemake.input.table == "t.csv" and snakemake.output["png"] == "f.png"


def test_running_the_command_again_reruns_the_job(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "script.py").write_text(
        "open(snakemake.output.png, 'w').write(snakemake.params.title + snakemake.config['name'] + snakemake.log[0])")
    path = _job_file({"name": " of a run"}, {"job_script": "script.py"}, title="Fig. 7")
    job.main([path, "fig07.log"])
    assert (tmp_path / "f.png").read_text() == "Fig. 7 of a runfig07.log"
