"""The regime map: its cells are the written rules with one parameter moved (checked on
generated layouts against the bands and the traffic kinds), the cells' summary against
hand-made rows, --quick's settings, and a two-cell --quick map end to end, then resumed."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ladfn_sumo.errors import LadfnError
from ladfn_sumo.experiments import regime
from ladfn_sumo.scenes import rules as scene_rules

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("cell", regime.cells(worlds=tuple(regime.WORLDS)), ids=lambda c: c.name)
def test_every_cell_draws_layouts_inside_its_band_and_with_its_traffic(cell):
    for k in range(12):
        layout = scene_rules.draw(0, k, cell.rules)
        assert scene_rules.check(layout, cell.rules) == []
        rich = [b for b in layout.blocks if b.kind == "rich"]
        assert rich, "every scene has features to move towards"
        assert all(cell.band[0] <= b.facade <= cell.band[1] for b in rich)
        assert regime.RUN[0] <= layout.run_length <= regime.RUN[1]
        sides = {t.lane for t in layout.traffic}
        if cell.traffic == "none":
            assert layout.traffic == ()
        elif cell.traffic == "beside":
            assert layout.traffic and rich[0].side not in sides  # vans only away from the features
        else:
            assert rich[0].side in sides  # a van between the ego and the features


def test_a_lone_world_is_one_facade_row_along_the_whole_run_and_nothing_else(tmp_path):
    from ladfn_sumo.scenes.road import netconvert

    cell = regime.Cell((26.0, 28.0), "none", world="lone")
    layout = scene_rules.draw(0, 3, cell.rules)
    (block,) = layout.blocks
    assert block.kind == "rich" and block.start == 0.0 and block.length == layout.run_length
    assert cell.name == "lone_f26-28_none"
    sumocfg = scene_rules.write(layout, tmp_path / "scene", netconvert(), cell.rules)
    poly = sumocfg.with_name(f"{layout.name}.poly.xml").read_text()
    assert "<poi" not in poly and poly.count("<poly") > 5  # buildings, no trees
    family = scene_rules.write(scene_rules.draw(0, 3, regime.Cell((26.0, 28.0), "none").rules), tmp_path / "rules",
                               netconvert(), regime.Cell((26.0, 28.0), "none").rules)
    assert "<poi" in family.with_name(f"{layout.name}.poly.xml").read_text()  # the family's poor stretches have trees
    with pytest.raises(LadfnError, match="lone world"):
        scene_rules.write(scene_rules.draw(0, 3, regime.Cell((26.0, 28.0), "none").rules), tmp_path / "bad",
                          netconvert(), cell.rules)


def test_scene_k_is_the_same_road_in_every_cell():
    """Only the facades' distance and the vans move between cells: the pairing across cells."""
    for k in range(6):
        layouts = [scene_rules.draw(0, k, cell.rules) for cell in regime.cells()]
        road = {(lay.lanes, lay.curve_deg, lay.run_length, lay.ego_lane,
                 tuple((b.kind, b.start, b.length, b.side) for b in lay.blocks)) for lay in layouts}
        assert len(road) == 1


def test_a_cells_summary_pairs_its_runs_by_scene(tmp_path):
    cell = regime.Cell((18.0, 20.0), "between")
    rows = []
    for k, (stanley, ladfn) in enumerate([(0.4, 0.2), (0.3, 0.3), (0.6, 0.2)]):
        for label, avg in (("Vanilla Stanley", stanley), ("LADFN", ladfn), ("Vanilla Stanley + F", stanley),
                           ("LADFN + F", 2 * ladfn)):
            rows.append({"scene": f"{cell.name}_g{k:03d}", "label": label, "lidar_range_m": 45.0, "seed": 0,
                         "odometry": "loam", "avg_drift_m": avg, "final_drift_m": avg, "distance_m": 100.0,
                         "collision": False, "end_reason": "goal"})
    rows.append({**rows[0], "scene": "f18-20_none_g000"})  # another cell's: not counted
    departed = {**rows[-2], "scene": f"{cell.name}_g003", "end_reason": "road departure", "avg_drift_m": 9.0}
    rows += [{**rows[-3], "scene": f"{cell.name}_g003"}, departed]  # a fourth scene whose LADFN + F left the road
    table = {c["pair"]: c for c in regime.summarise(cell, rows, "loam")}
    assert table["no filter"]["scenes"] == 3 and table["+F"]["scenes"] == 4
    assert table["no filter"]["ratio_avg"] == pytest.approx(np.exp(np.mean(np.log([2.0, 1.0, 3.0]))))
    # the departed run's pair is not in the ratio (it drifted over a shorter road) but counted beside it
    assert table["+F"]["ratio_avg"] == pytest.approx(np.exp(np.mean(np.log([1.0, 0.5, 1.5]))))
    assert table["+F"]["pairs"] == 3 and table["+F"]["departures_ladfn"] == 1 and table["+F"]["departures_stanley"] == 0
    assert "| 4 | 3 |" in regime.markdown([table["+F"]]) and "| 0 / 1 |" in regime.markdown([table["+F"]])
    assert table["no filter"]["stanley_final_pct"] == pytest.approx(0.4)
    assert table["no filter"]["low_avg"] <= table["no filter"]["ratio_avg"] <= table["no filter"]["high_avg"]
    assert "**" not in regime.markdown([table["+F"]])  # an interval reaching below 1 is not marked
    regime.heatmap(tmp_path / "map.png", list(table.values()))
    assert (tmp_path / "map.png").stat().st_size > 0


def test_a_map_folder_refuses_another_seed(tmp_path):
    regime.claim(tmp_path, 0, regime.RUN)
    regime.claim(tmp_path, 0, regime.RUN)  # the same map: resumes
    with pytest.raises(LadfnError, match="family seed 0"):
        regime.claim(tmp_path, 1, regime.RUN)


def test_quick_is_two_cells_of_one_short_scene_with_loam():
    sys.path.insert(0, str(ROOT / "tools"))
    import regime_map

    quick = regime_map.parse(["--quick"])
    assert (quick.bands, quick.traffic, quick.scenes, quick.estimators, quick.run) == (
        [(22.0, 24.0)], ["none", "between"], 1, ["loam-lidar"], (60.0, 60.0))
    default = regime_map.parse([])
    assert default.run == regime.RUN and len(default.bands) == len(regime.BANDS) and default.scenes == 8
    assert default.worlds == ["rules"]


def test_a_small_map_end_to_end_then_resume_runs_nothing(tmp_path):
    out = tmp_path / "map"  # --quick's cell with traffic (both pairs), the runs shortened to 30 m for the suite
    command = [sys.executable, str(ROOT / "tools" / "regime_map.py"), "--bands", "22-24", "--traffic", "between",
               "--scenes", "1", "--estimators", "loam", "--run", "30-30", "--jobs", "2", "--out", str(out)]
    first = subprocess.run(command, capture_output=True, text=True)
    assert first.returncode == 0, first.stderr[-2000:]
    assert "4 runs, 0 already done, 4 to run" in first.stdout
    with open(out / "cells.csv") as handle:
        cells = list(csv.DictReader(handle))
    assert [(c["traffic"], c["pair"]) for c in cells] == [("between", "no filter"), ("between", "+F")]
    assert all(float(c["ratio_avg"]) > 0 and c["scenes"] == "1" for c in cells)
    with open(out / "results.csv") as handle:
        runs = list(csv.DictReader(handle))
    assert len(runs) == 4 and all(r["end_reason"] == "goal" for r in runs)
    assert (out / "heatmap.png").is_file()
    assert "| rules | 22-24 | between | loam | +F | 1 |" in (out / "summary.md").read_text()
    second = subprocess.run(command, capture_output=True, text=True)
    assert second.returncode == 0, second.stderr[-2000:]
    assert "4 runs, 4 already done, 0 to run" in second.stdout  # another seed is refused: test_a_map_folder_refuses...
    (tmp_path / "variant.yaml").write_text("planner: {start_hold: 0}\n")
    variant = subprocess.run(command + ["--config", str(tmp_path / "variant.yaml")], capture_output=True, text=True)
    assert variant.returncode == 2 and len(variant.stderr.strip().splitlines()) == 1, variant.stderr[-2000:]
    assert "holds runs made with the default settings" in variant.stderr and not (out / "settings.yaml").exists()
