"""The closeness curve's stretches stand where they say, and its tables and figure read the
rows they are given (the drives themselves: tools/closeness_curve.py --quick)."""

from __future__ import annotations

import importlib.util

import numpy as np
import shapely
import sumolib
from conftest import ROOT

from ladfn_sumo.scenes.road import netconvert
from ladfn_sumo.scenes.stretches import write_stretch
from ladfn_sumo.simulation.scenario import load_scenario
from ladfn_sumo.world.static import read_shapes


def _tool():
    spec = importlib.util.spec_from_file_location("closeness_curve", ROOT / "tools" / "closeness_curve.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_stretch_has_one_facade_row_at_its_distance_and_nothing_else(tmp_path):
    cfg = write_stretch(tmp_path / "s", 24.0, netconvert())
    scenario = load_scenario(cfg)
    centre = shapely.LineString(sumolib.net.readNet(str(scenario.net_file)).getEdge("road").getShape())
    shapes = read_shapes(scenario.additional_files[0])
    assert shapes and {s.type for s in shapes} == {"building"}
    for shape in shapes:
        footprint = shapely.Polygon(shape.points)
        assert 23.5 - 0.01 <= centre.distance(footprint) <= 24.5 + 0.01
        assert footprint.centroid.y > 0  # all on the left
    assert scenario.run_length == 150.0


def test_the_curves_table_and_figure_read_their_rows(tmp_path):
    tool = _tool()
    rows = [{"distance_m": d, "lane": lane, "seed": s, "estimator": "loam", "drift_pct": v, "z_pct": 0.1}
            for d, lane, s, v in ((22.0, "lane centre", 0, 0.2), (22.0, "lane centre", 1, 0.4),
                                  (22.0, "hugging", 0, 0.1), (22.0, "hugging", 1, 0.1), (26.0, "lane centre", 0, 50.0),
                                  (26.0, "hugging", 0, 0.1))]
    table = tool.summary_markdown(rows)
    assert "| 22 | loam | 0.30 ± 0.10 | 0.10 ± 0.00 | 3.0x |" in table and "| 26 | loam | 50.00" in table
    tool.figure(tmp_path / "curve.png", rows)
    assert (tmp_path / "curve.png").stat().st_size > 10_000
    assert np.isclose(tool.LANES["hugging"] - tool.LANES["lane centre"], 3.5)
