"""Scenes built by the written rules: drawn layouts keep the rules (checked on the written
files, against the road netconvert built), broken layouts are refused, the generator's
family is fixed by its seed, written once, and its scenes load and run."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
import shapely
import sumolib
from conftest import ROOT

from ladfn_sumo.errors import LadfnError
from ladfn_sumo.scenes import rules as scenes
from ladfn_sumo.scenes.road import netconvert
from ladfn_sumo.simulation.scenario import load_scenario
from ladfn_sumo.world.static import read_shapes


def test_drawn_layouts_keep_the_rules_and_are_fixed_by_their_seed():
    family = [scenes.draw(0, k) for k in range(300)]
    assert family == [scenes.draw(0, k) for k in range(300)] and family != [scenes.draw(1, k) for k in range(300)]
    rules = scenes.RULES
    for layout in family:
        assert scenes.check(layout) == []
        assert rules.run_length[0] <= layout.run_length <= rules.run_length[1]
        assert 0 < layout.ego_lane < layout.lanes - 1
        rich = [b for b in layout.blocks if b.kind == "rich"]
        assert rich and all(rules.rich_facade[0] <= b.facade <= rules.rich_facade[1] for b in rich)
        assert all(t.type == "van" and t.speed == scenes.CRUISE and abs(t.lane) == 1 for t in layout.traffic)
        assert not layout.traffic or any(t.lane == rich[0].side for t in layout.traffic)
    dynamic = [layout for layout in family if layout.traffic]
    assert 0.45 < len(dynamic) / len(family) < 0.75 and {1, 2} == {len(layout.traffic) for layout in dynamic}
    curved = [layout for layout in family if layout.curve_deg]
    assert 0.35 < len(curved) / len(family) < 0.65
    sides = [b.side for layout in family for b in layout.blocks if b.kind == "rich"]
    assert 0.4 < sides.count(1) / len(sides) < 0.6


@pytest.mark.parametrize("change, broken", [
    (lambda l: replace(l, blocks=(replace(l.blocks[0], facade=10.0),) + l.blocks[1:]), "facade distance 10"),
    (lambda l: replace(l, ego_lane=0), "not a middle lane"),
    (lambda l: replace(l, run_length=600.0), "run length 600"),
    (lambda l: replace(l, traffic=(replace(l.traffic[0], speed=5.0),)),
     "not a van at the cruise speed"),
])
def test_a_layout_that_breaks_a_rule_is_refused_with_the_rule(tmp_path, change, broken):
    layout = next(l for l in (scenes.draw(0, k) for k in range(50)) if l.traffic and l.blocks[0].kind == "rich")
    bad = change(layout)
    assert any(broken in line for line in scenes.check(bad))
    with pytest.raises(LadfnError, match="breaks the scene rules"):
        scenes.write(bad, tmp_path / "bad", netconvert())
    assert not (tmp_path / "bad").exists()


def test_every_pair_of_vans_is_checked_not_only_the_first_two():
    layout = next(l for l in (scenes.draw(0, k) for k in range(50)) if len(l.traffic) == 2)
    van = layout.traffic[0]
    third = replace(van, lane=-van.lane, gap=layout.traffic[1].gap + 3.0)  # in the second van's lane, 3 m from it
    crowded = replace(layout, traffic=layout.traffic + (third,))
    assert any("another van in its lane less than 9 m away" in line
               for line in scenes.check(crowded, replace(scenes.RULES, vans=(1, 3))))
    spaced = replace(crowded, traffic=layout.traffic + (replace(third, gap=layout.traffic[1].gap + 9.5),))
    assert not any("9 m" in line for line in scenes.check(spaced, replace(scenes.RULES, vans=(1, 3))))


def test_the_written_world_stands_where_the_rules_say(tmp_path):
    """Measured on the files: each building's facade from the centre of the road netconvert
    built, inside the band and on its block's side; every tree outside the rich side's blocks
    and inside the poor band."""
    layout = next(l for l in (scenes.draw(0, k) for k in range(50)) if l.curve_deg and len(l.blocks) >= 3)
    cfg = scenes.write(layout, tmp_path / layout.name, netconvert())
    scenario = load_scenario(cfg)
    edge = sumolib.net.readNet(str(scenario.net_file)).getEdge("road")
    centre = shapely.LineString(edge.getShape())
    shapes = read_shapes(scenario.additional_files[0])
    buildings = [s for s in shapes if s.type == "building"]
    trees = [s for s in shapes if s.type == "tree"]
    assert buildings and trees
    band = scenes.RULES.rich_facade
    for shape in buildings:
        footprint = shapely.Polygon(shape.points)
        assert band[0] - 0.05 <= centre.distance(footprint) <= band[1] + 0.05
    for shape in trees:
        assert scenes.RULES.poor_trees[0] - 0.05 <= centre.distance(shapely.Point(shape.points[0])) <= \
            scenes.RULES.poor_trees[1] + 0.05
    # each building's side is its block's: the sign of the cross product with the road's direction
    along = np.array([centre.project(shapely.Polygon(s.points).centroid) for s in buildings])
    start = centre.project(shapely.Point(edge.getShape()[0])) + scenes.LEAD_IN
    for shape, s in zip(buildings, along):
        block = next(b for b in layout.blocks if b.kind == "rich" and b.start - 1 <= s - start <= b.end + 1)
        a, b = np.array(centre.interpolate(s - 0.5).coords[0]), np.array(centre.interpolate(s + 0.5).coords[0])
        c = np.array(shapely.Polygon(shape.points).centroid.coords[0])
        u, v = b - a, c - a
        assert np.sign(u[0] * v[1] - u[1] * v[0]) == block.side


def test_the_generator_writes_a_family_once_and_its_scenes_run(tmp_path):
    from ladfn_sumo.config import load_config
    from ladfn_sumo.loop import ClosedLoop

    tool = [sys.executable, str(ROOT / "tools" / "generate_scenes.py"), "--seed", "3", "--count", "2",
            "--out", str(tmp_path / "family")]
    done = subprocess.run(tool, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    listed = (tmp_path / "family" / "family.txt").read_text().splitlines()
    assert listed[1:] == [scenes.draw(3, k).describe() for k in range(2)]
    again = subprocess.run(tool, capture_output=True, text=True)
    assert again.returncode == 2 and again.stderr.count("\n") == 1 and "--overwrite" in again.stderr
    assert [p.name for p in tmp_path.iterdir()] == ["family"]  # no staging folder left
    # a scene of the family runs a short closed loop (its first 30 m, the pose from the truth)
    cfg = sorted((tmp_path / "family").rglob("*.sumocfg"))[0]
    config = load_config(None, {"run": {"method": "ladfn"}, "odometry": {"backend": "oracle"}})
    scenario = replace(load_scenario(cfg), run_length=30.0)
    result = ClosedLoop(scenario, config).run()
    assert result.metrics["end_reason"] == "goal" and result.metrics["distance_m"] > 29.0


def test_the_paper_scenes_follow_the_rules_and_section_vi_b():
    paper = scenes.PAPER
    assert list(paper) == [f"scene{k}" for k in range(1, 6)]
    for name, layout in paper.items():
        assert scenes.check(layout) == [], name
        assert 100.0 <= layout.run_length <= 500.0
    assert not paper["scene1"].traffic and not paper["scene4"].traffic  # static
    assert all(1 <= len(paper[n].traffic) <= 2 for n in ("scene2", "scene3", "scene5"))  # up to two moving vehicles
    assert sum(bool(layout.curve_deg) for layout in paper.values()) >= 1


def test_the_shipped_scenes_are_the_paper_layouts_written_by_the_rules(tmp_path):
    """scenarios/scene1..5 and networks/scene1..5 are what ``generate_scenes.py --paper --install``
    writes from scenes.PAPER, file for file (the net: its road's geometry, netconvert's header aside)."""
    tool = netconvert()
    for name, layout in scenes.PAPER.items():
        scenes.write(layout, tmp_path / name, tool)
        shipped = ROOT / "networks" / name
        for suffix in ("nod.xml", "edg.xml", "poly.xml"):
            assert (tmp_path / name / f"{name}.{suffix}").read_text() == (shipped / f"{name}.{suffix}").read_text(), \
                f"{name}.{suffix}"
        assert (tmp_path / name / f"{name}.rou.xml").read_text() == (ROOT / "scenarios" / f"{name}.rou.xml").read_text()
        ours, theirs = (sumolib.net.readNet(str(p)).getEdge("road").getLanes() for p in
                        (tmp_path / name / f"{name}.net.xml", shipped / f"{name}.net.xml"))
        assert [lane.getShape() for lane in ours] == [lane.getShape() for lane in theirs]
        assert load_scenario(ROOT / "scenarios" / f"{name}.sumocfg").run_length == layout.run_length
