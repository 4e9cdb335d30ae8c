"""Any SUMO road runs: a netgenerate grid with no polygons gets a procedural dressing."""

from __future__ import annotations

import subprocess

import numpy as np
from conftest import sumo_tool, write_sumocfg

from ladfn_sumo.cosim import CoSimulation
from ladfn_sumo.simulation.scenario import load_scenario
from ladfn_sumo.simulation.scripted import ScriptedEgo
from ladfn_sumo.world.labels import Label


def test_netgenerate_grid_without_polygons_runs_and_is_dressed(tmp_path):
    subprocess.run([sumo_tool("netgenerate"), "--grid", "--grid.number", "3", "--grid.length", "90",
                    "--default.lanenumber", "2", "-o", str(tmp_path / "grid.net.xml")], check=True, capture_output=True)
    (tmp_path / "r.rou.xml").write_text(
        '<routes><vType id="car" length="4.5" width="1.8" height="1.5"/>'
        '<vehicle id="ego" type="car" depart="0" departPos="5"><route edges="A0B0 B0C0"/>'
        '<param key="ladfn.ego" value="true"/></vehicle>'
        '<vehicle id="other" type="car" depart="0"><route edges="A1B1 B1C1"/></vehicle></routes>')
    scenario = load_scenario(write_sumocfg(tmp_path, "grid.net.xml", "r.rou.xml"))
    with CoSimulation(scenario, seed=0) as sim:
        layout = sim.layout
        assert len(layout.buildings) >= 10 and len(layout.trees) >= 5
        assert not any(b.intersects(layout.road) for b in layout.buildings)
        box = sim.start()
        s0, y = sim.frame.to_frenet(np.array([[box.x, box.y]]))[0]
        ego = ScriptedEgo(sim.frame, s0, y, 8.0)
        labels = set()
        for k in range(1, 6):
            labels |= set(np.unique(sim.tick(ego.pose(0.1 * k)).scan.label))
    assert {Label.ROAD, Label.BUILDING} <= labels
