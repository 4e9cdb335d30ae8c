"""The published folders: each made by a target's commands with its manifest, the listing,
the generated README, and publishing itself (staged, never half-replaced)."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from conftest import ROOT

from ladfn_sumo.experiments import published

TOOL = ROOT / "tools" / "reference.py"


def test_every_published_folder_is_a_targets_and_holds_its_manifest_and_files():
    folders = {p.name for p in published.REFERENCE.iterdir() if p.is_dir()} - {"configs"}
    assert folders <= set(published.BY_NAME), folders - set(published.BY_NAME)  # no folder that no command makes
    for name in folders:
        held = published.manifest(published.REFERENCE / name)
        assert held is not None and held["target"] == name, name
        assert held["commands"] == published.BY_NAME[name].commands(), name  # the commands that make it today
        assert all((published.REFERENCE / name / f).is_file() for f in held["files"]), name
        assert held["regenerated"] or held["stitched"], name  # an old folder says what it was made of
        settings = published.BY_NAME[name].settings
        assert not settings or (published.CONFIGS / settings).is_file(), name
    assert (published.REFERENCE / "README.md").read_text() == published.readme()  # generated, current


def test_the_list_names_every_folder_and_a_wrong_name_is_one_line():
    done = subprocess.run([sys.executable, str(TOOL), "--list"], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    assert all(f"| {t.name} |" in done.stdout for t in published.TARGETS)
    assert "python tools/regime_map.py --config tools/reference/configs/grow.yaml --reuse results/reference/regime" \
        in done.stdout  # a variant takes its base's runs
    bad = subprocess.run([sys.executable, str(TOOL), "--only", "nope"], capture_output=True, text=True, cwd=ROOT)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "--only nope" in bad.stderr


def test_publishing_copies_the_files_with_a_manifest_and_replaces_only_a_whole_folder(tmp_path):
    target = published.Target("demo", "a demo", (published.Step("python tools/x.py --out {work}"),),
                              ("results.csv", "summary.md"), 1.0, settings="grow.yaml")
    work, dest = tmp_path / "work", tmp_path / "reference" / "demo"
    work.mkdir()
    (work / "results.csv").write_text("scene,commit,reused_from\na,abc,\nb,abc,base/b\nc,def,\n")
    (work / "summary.md").write_text("a table\n")
    published.publish(target, work, dest, {"commands": ["x"], "commit": "abc", "wall_s": 1.0})
    held = json.loads((dest / "manifest.json").read_text())
    assert held["regenerated"] and held["commit"] == "abc" and held["configuration"]["settings"] == "grow.yaml"
    assert held["runs"] == {"count": 3, "commits": {"abc": 2, "def": 1}, "reused": 1}  # "def": a stitched folder
    assert "edge_clearance_growth: 0.0035" in (dest / "config.yaml").read_text()
    assert held["machine"]["cores"] >= 1 and held["packages"]["libsumo"]
    assert held["packages"]["torch"].startswith("2.13.0")
    (work / "summary.md").unlink()
    with pytest.raises(FileNotFoundError, match="summary.md"):
        published.publish(target, work, dest, {"commands": ["x"], "commit": "new", "wall_s": 1.0})
    assert json.loads((dest / "manifest.json").read_text())["commit"] == "abc"  # the folder as it was
    assert sorted(p.name for p in dest.parent.iterdir()) == ["demo"]  # nothing staged left
