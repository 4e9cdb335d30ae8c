"""A run's provenance: its inputs (the scene's files, the configuration it reads, the
commit), the resume rule that a finished run must be the job's, and a variant taking its
base's runs whose inputs are identical — on real runs of a tiny scene."""

from __future__ import annotations

import json

import pytest
import yaml
from conftest import routes, straight_network, write_sumocfg

from ladfn_sumo.config import dump_config, load_config
from ladfn_sumo.errors import LadfnError
from ladfn_sumo.experiments import provenance, sweep


@pytest.fixture
def scene(tmp_path):
    straight_network(tmp_path, length=100.0)
    routes(tmp_path, "", run_length=15.0)
    return write_sumocfg(tmp_path, "n.net.xml", "r.rou.xml", name="tiny")


def _digest(overrides: dict) -> str:
    return provenance.config_digest(load_config(None, overrides).model_dump(mode="json"))


def test_the_configuration_a_run_reads_is_its_digest(scene):
    config = load_config(None, {"run": {"method": "ladfn"}})
    written = yaml.safe_load(dump_config(config))  # what config.yaml holds: the same digest as the model
    assert provenance.config_digest(written) == provenance.config_digest(config.model_dump(mode="json"))
    assert _digest({"casting": {"threads": 1}, "odometry": {"threads": 2}}) == _digest({})  # hardware, not results
    stanley = {"run": {"method": "stanley"}}
    assert _digest({**stanley, "planner": {"start_hold": 0.0, "edge_clearance": 1.5}}) == _digest(stanley)
    assert _digest({**stanley, "planner": {"junction_hold": 10.0}}) != _digest(stanley)  # Stanley reads this one
    assert _digest({"planner": {"start_hold": 0.0}}) != _digest({})  # LADFN reads them all
    assert _digest({**stanley, "lidar": {"range": 50.0}}) != _digest(stanley)


def test_a_scenes_digest_is_its_files_bytes_wherever_they_lie(scene, tmp_path):
    moved = tmp_path / "elsewhere"
    moved.mkdir()
    for name in ("tiny.sumocfg", "n.net.xml", "r.rou.xml"):
        (moved / name).write_bytes((scene.parent / name).read_bytes())
    assert provenance.scene_digest(moved / "tiny.sumocfg") == provenance.scene_digest(scene)
    (moved / "r.rou.xml").write_text((moved / "r.rou.xml").read_text().replace('value="15.0"', 'value="16.0"'))
    assert provenance.scene_digest(moved / "tiny.sumocfg") != provenance.scene_digest(scene)


def _jobs(scene, settings: str = "", commit: str = "c0ffee") -> list[sweep.Job]:
    return [sweep.Job(str(scene), "tiny", label, 45.0, 0, "loam", settings=settings, commit=commit)
            for label in ("Vanilla Stanley", "LADFN")]


def test_a_variant_takes_vanilla_stanleys_run_by_its_inputs_and_a_foreign_run_is_refused(scene, tmp_path):
    base, variant = tmp_path / "base", tmp_path / "variant"
    stanley0, ladfn0 = _jobs(scene)
    sweep.run_job(stanley0, base)  # a real run; LADFN's base run is its inputs (what reuse compares) and metrics
    assert json.loads((base / stanley0.folder / "inputs.json").read_text())["commit"] == "c0ffee"
    scene_sha, config_sha = sweep.job_inputs(ladfn0)
    (base / ladfn0.folder).mkdir(parents=True)
    (base / ladfn0.folder / "metrics.json").write_text("{}")
    (base / ladfn0.folder / "inputs.json").write_text(json.dumps({"scene": scene_sha, "config": config_sha,
                                                                  "commit": "c0ffee"}))
    hold0 = yaml.safe_dump({"planner": {"start_hold": 0.0}})
    stanley, ladfn = _jobs(scene, hold0)
    assert sweep.reuse([stanley, ladfn], variant, base) == [ladfn]  # LADFN reads the hold: it must run
    copied = variant / stanley.folder
    assert (copied / "metrics.json").read_bytes() == (base / stanley.folder / "metrics.json").read_bytes()
    assert json.loads((copied / "inputs.json").read_text())["reused_from"] == str(base / stanley.folder)
    assert sweep.pending([stanley, ladfn], variant) == [ladfn]  # the copy is the job's run
    rows = sweep.collect([stanley], variant)
    assert rows[0]["commit"] == "c0ffee" and rows[0]["reused_from"] == str(base / stanley.folder)
    for commit in ("other", "c0ffee" + provenance.DIRTY):  # another commit, or uncommitted code: run again
        assert sweep.reuse([_jobs(scene, hold0, commit)[0]], tmp_path / commit, base) != []
        assert not (tmp_path / commit).exists()

    assert sweep.pending([stanley0], base) == []  # resuming: the run is the job's
    other = sweep.Job(stanley0.scenario, "tiny", stanley0.label, 45.0, 0, "loam",
                      settings=yaml.safe_dump({"lidar": {"noise_std": 0.0}}), commit="c0ffee")
    with pytest.raises(LadfnError, match="holds a run of other settings"):
        sweep.pending([other], base)
    (base / stanley0.folder / "inputs.json").write_text(json.dumps({"scene": "another", "config": "x", "commit": "c"}))
    with pytest.raises(LadfnError, match=r"tiny/loam/stanley/r45/s0 holds a run"):
        sweep.pending([stanley0], base)


def test_the_commit_is_dirty_only_where_the_code_differs_from_it(tmp_path):
    import subprocess

    def git(*args):
        subprocess.run(["git", "-C", str(tmp_path), *args], check=True, capture_output=True)

    git("init", "-q")
    (tmp_path / "code.py").write_text("x = 1\n")
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "page.md").write_text("a page\n")
    git("add", "-A")
    git("-c", "user.name=t", "-c", "user.email=t@t", "commit", "-q", "-m", "one")
    clean = provenance.source_commit.__wrapped__(tmp_path)
    assert len(clean) == 40 and not clean.endswith(provenance.DIRTY)
    (tmp_path / "docs" / "page.md").write_text("another page\n")  # pages and published folders are not code
    (tmp_path / "tools" / "reference").mkdir(parents=True)
    (tmp_path / "tools" / "reference" / "new.csv").write_text("1\n")
    assert provenance.source_commit.__wrapped__(tmp_path) == clean
    (tmp_path / "more.py").write_text("y = 2\n")  # new code, not committed
    assert provenance.source_commit.__wrapped__(tmp_path) == clean + provenance.DIRTY
