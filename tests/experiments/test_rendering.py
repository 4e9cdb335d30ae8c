"""The README's and docs' numbers are their files': every marked number and table is what
the published files give, a number changed by hand is caught, and each kind of value is
checked on a hand-made reference folder."""

from __future__ import annotations

import csv
import math
import subprocess
import sys

import pytest
from conftest import ROOT

from ladfn_sumo.experiments import rendering, sweep

TOOL = ROOT / "tools" / "render_docs.py"


def test_every_marked_number_and_table_of_the_readme_and_docs_is_its_files():
    source = rendering.Source()
    marked = 0
    for page in rendering.pages():
        text = page.read_text()
        marked += len(rendering.INLINE.findall(text)) + len(rendering.BLOCK.findall(text))
        assert rendering.stale(text, source, page) == [], page
    assert marked > 20  # the headline and the docs' figures are marked, not typed


def test_a_number_changed_by_hand_is_caught_and_rendered_back(tmp_path):
    readme = (ROOT / "README.md").read_text()
    first = rendering.INLINE.search(readme)
    changed = readme[:first.start("text")] + "9.99x" + readme[first.end("text"):]
    page = tmp_path / "README.md"
    page.write_text(changed)
    source = rendering.Source()
    assert [key for key, _, _ in rendering.stale(changed, source, ROOT / "README.md")] == [first["key"]]
    check = subprocess.run([sys.executable, str(TOOL), "--check", str(page)], capture_output=True, text=True, cwd=ROOT)
    assert check.returncode == 1 and first["key"] in check.stdout and "9.99x" in check.stdout
    assert subprocess.run([sys.executable, str(TOOL), str(page)], cwd=ROOT).returncode == 0
    assert page.read_text() == readme  # written back from its file
    table = rendering.BLOCK.search(readme)
    edited = readme[:table.start("text")] + table["text"].replace("[", "(", 1) + readme[table.end("text"):]
    assert [key for key, _, _ in rendering.stale(edited, source, ROOT / "README.md")] == [table["key"]]


@pytest.fixture
def reference(tmp_path):
    """A sweep of two scenes (Stanley / LADFN ratios 2 and 8 in one, 1 in the other) and a
    map of two cells."""
    (tmp_path / "demo").mkdir()
    rows = []
    for scene, ratios in (("s1", (2.0, 8.0)), ("s2", (1.0, 1.0))):
        for seed, ratio in enumerate(ratios):
            for label, drift, end in (("Vanilla Stanley", ratio, "goal"), ("LADFN", 1.0, "goal")):
                rows.append({"scene": scene, "label": label, "method": sweep.METHODS[label][0], "filter": False,
                             "lidar_range_m": 45.0, "seed": seed, "odometry": "loam", "avg_drift_m": drift,
                             "final_drift_m": drift, "distance_m": 100.0 * (seed + 1), "end_reason": end,
                             "collision": False})
    rows[-1]["end_reason"] = sweep.DEPARTURE  # s2 seed 1's LADFN: that pair is left out
    sweep.write_csv(rows, tmp_path / "demo" / "results.csv")
    (tmp_path / "map").mkdir()
    with open(tmp_path / "map" / "cells.csv", "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=["band", "traffic", "estimator", "pair", "ratio_avg", "low_avg",
                                                    "high_avg", "pairs"])
        writer.writeheader()
        writer.writerow({"band": "22-24", "traffic": "none", "estimator": "loam", "pair": "no filter",
                         "ratio_avg": 1.234, "low_avg": 1.01, "high_avg": 1.5, "pairs": 8})
        writer.writerow({"band": "26-28", "traffic": "none", "estimator": "loam", "pair": "no filter",
                         "ratio_avg": 0.9, "low_avg": 0.7, "high_avg": 1.1, "pairs": 7})
    return rendering.Source(tmp_path)


def test_each_kind_of_value_on_a_hand_made_reference(reference):
    v = lambda key: rendering.value(reference, key)  # noqa: E731
    assert v("pair:demo:loam:no filter:avg:s1") == "4.00x [2.00, 8.00]"  # sqrt(2 * 8), resampling the two pairs
    overall = math.exp((math.log(2) + math.log(8) + math.log(1)) / 3)  # s2's departed pair left out
    assert v("pair:demo:loam:no filter|ratio") == f"{overall:.2f}x"
    assert v("count:demo:*:LADFN:end_reason=road departure") == "1" and v("count:demo:loam:*") == "8"
    assert v("stanley:demo:loam:no filter") == "1.50"  # final drift % of 100 / 200 m: 2, 4, 1, 0.5 -> median 1.5
    assert v("drift:demo:loam:Vanilla Stanley") == "0.50–4.00"
    assert v("run:demo:s1:LADFN:45:1:loam:distance_m|.0f") == "200"
    assert v("cell:map:22-24:none:loam:no filter") == "1.23x [1.01, 1.50]"
    assert v("cell:map:26-28:none:loam:no filter:pairs") == "7"
    assert v("span:map:ratio_avg:traffic=none") == "0.90–1.23x"
    with pytest.raises(rendering.RenderError, match="no cell"):
        v("cell:map:14-16:none:loam:no filter")
    with pytest.raises(rendering.RenderError, match="no such kind"):
        v("nope:1")
