"""Scenes built by written rules: the paper's five (§VI-B) and a seeded family drawn
from the same rules (``tools/generate_scenes.py``).

A scene is one road (netconvert's plain XML, built with ``netconvert``), the world along
it as SUMO polygons and POIs, and the ego with its traffic written by
``simulation.authoring`` (``tools/make_scenario.py``'s code). What stands where follows
``RULES`` (docs/scenes.md: the table) and ``check`` refuses a layout that breaks them, so the
five scenes and every generated one are held to the same rules:

- the road: 3-4 lanes of 3.5 m, straight or one bend; the ego starts from rest in a
  middle lane, so it can move towards either side;
- along it, blocks: *rich* blocks of buildings with detailed facades on one side at a
  facade distance inside ``RULES.rich_facade`` of the road centre, and *poor* stretches
  between them (ground and trees far apart on both sides); the side opposite a rich
  block is poor too, so where the ego drives decides what it sees; the first rich block
  starts within the first 60 % of the run; in a *lone* world (``Rules.lone``, the regime
  map's test of the closeness curve) one rich block runs the whole way and nothing else stands;
- traffic (dynamic scenes): up to two vans at the ego's cruise speed with SUMO's speed
  deviation 0, in the lanes next to the ego's, within a few metres of it, at least one
  on the side of the first rich block (between the ego and the features, occluding
  them even when filtered). SUMO drives them. Everything starts from rest together.

Scene ``k`` of family seed ``S`` is drawn from ``numpy.random.default_rng([S, k])`` alone.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ladfn_sumo.errors import LadfnError
from ladfn_sumo.geometry import Polyline
from ladfn_sumo.scenes import authoring
from ladfn_sumo.scenes.authoring import GOAL_MARGIN, Traffic
from ladfn_sumo.scenes.road import building_poly, centre_line, write_road

CRUISE = 8.0  # [m/s] the ego's, and the accompanying vans'
LEAD_IN = 30.0  # [m] of road before the ego's start (room for traffic behind it)


@dataclass(frozen=True)
class Rules:
    """The design rules every scene follows (docs/scenes.md: the table)."""

    run_length: tuple[float, float] = (100.0, 500.0)  # [m] the paper's 100-500 m
    lanes: tuple[int, int] = (3, 4)
    curve_deg: tuple[float, float] = (20.0, 60.0)  # |heading change| of a curved road
    # [m] facade distance from the road centre: where closeness pays. Open loop, 150 m, nothing
    # nearer (calibration (h, i); a scan of the distance, 2 seeds): facades at 18 m drift 0.04 %
    # of distance at the lane centre, 21 m 0.07 %, 22 m 0.16 %, 23 m 0.38 %, 24 m 0.82 %, 25 m
    # 51 % (one seed loses the motion), 30 m 100 %; 3.5 m closer (hugging) 23 m -> 0.05 %
    rich_facade: tuple[float, float] = (22.0, 24.0)
    rich_length: tuple[float, float] = (60.0, 120.0)  # [m] a rich block
    poor_length: tuple[float, float] = (60.0, 160.0)  # [m] a poor stretch between rich blocks
    poor_trees: tuple[float, float] = (14.0, 18.0)  # [m] trees of poor stretches, from the road centre
    poor_tree_spacing: tuple[float, float] = (30.0, 45.0)  # [m] along the road, each side
    vans: tuple[int, int] = (1, 2)  # in a dynamic scene
    van_gap: tuple[float, float] = (-4.0, 10.0)  # [m] a van's front ahead of the ego's front
    dynamic: float = 0.6  # the share of scenes with traffic (the regime map moves it: 0 or 1)
    # True: the first van in the lane on the first rich block's side (between the ego and the features), a
    # second on the other side by even odds; False: vans only in the lane away from it (beside, never between)
    vans_between: bool = True
    # True: one rich block along the whole run on one side and nothing else — no poor stretches, no trees — the
    # closeness curve's world (scenes.stretches) on the rules' road: past ~25 m the lane centre loses the motion
    # there and hugging holds (docs/regime.md). False: blocks alternate as above (the family's)
    lone: bool = False


RULES = Rules()


@dataclass(frozen=True)
class Block:
    kind: str  # "rich" or "poor"
    start: float  # [m] along the road from the ego's start
    length: float  # [m]
    side: int = 0  # rich: +1 left, -1 right (0 for poor)
    facade: float = 0.0  # [m] rich: the facades' distance from the road centre

    @property
    def end(self) -> float:
        return self.start + self.length


@dataclass(frozen=True)
class SceneLayout:
    name: str
    lanes: int
    curve_deg: float  # heading change over the run, + = left; 0 straight
    run_length: float  # [m]
    ego_lane: int  # 0 = rightmost
    blocks: tuple[Block, ...]
    traffic: tuple[Traffic, ...] = ()
    seed: int = 0  # of the world's details (building sizes, tree positions): default_rng([seed, index, 1])
    index: int = 0
    note: str = ""

    def describe(self) -> str:
        shape = "straight" if abs(self.curve_deg) < 1.0 else f"bend {self.curve_deg:+.0f} deg"
        blocks = ", ".join(f"{b.kind} {b.start:.0f}-{b.end:.0f} m" + (f" {'left' if b.side > 0 else 'right'} "
                                                                      f"{b.facade:g} m" if b.kind == "rich" else "")
                           for b in self.blocks)
        vans = "; ".join(f"{t.type} lane {t.lane:+d} gap {t.gap:+.1f} m {t.speed:g} m/s" for t in self.traffic)
        return (f"{self.name}: {self.lanes} lanes, {shape}, {self.run_length:.0f} m, ego lane {self.ego_lane}; "
                f"{blocks}; {vans or 'static'}")


def _blocks(*spec) -> tuple[Block, ...]:
    """Blocks from (kind, length[, side, facade]) in order along the road."""
    out, at = [], 0.0
    for kind, length, *rich in spec:
        out.append(Block(kind, at, length, *rich))
        at += length
    return tuple(out)


# The paper's five scenes (§VI-B: runs of 100-500 m; 1 and 4 static; 2, 3 and 5 with up to
# two moving vehicles; one curved), laid out by the rules before any of them was run.
PAPER = {
    "scene1": SceneLayout("scene1", 3, 0.0, 200.0, 1, _blocks(("rich", 80.0, 1, 23.0), ("poor", 60.0),
                                                              ("rich", 100.0, -1, 23.0)),
                          note="static; the rich side switches halfway"),
    "scene2": SceneLayout("scene2", 3, 60.0, 300.0, 1, _blocks(("poor", 70.0), ("rich", 110.0, -1, 22.5),
                                                               ("poor", 70.0), ("rich", 90.0, 1, 23.5)),
                          (Traffic("van", -1, 2.0, CRUISE), Traffic("van", 1, 6.0, CRUISE)),
                          note="a 60 degree left bend; the first rich block on the outer side, a van beside it"),
    "scene3": SceneLayout("scene3", 3, 0.0, 200.0, 1, _blocks(("rich", 110.0, 1, 22.5), ("poor", 90.0)),
                          (Traffic("van", 1, 1.0, CRUISE), Traffic("van", -1, 8.0, CRUISE)),
                          note="a van beside the ego between it and the features"),
    "scene4": SceneLayout("scene4", 3, 0.0, 350.0, 1, _blocks(("rich", 100.0, -1, 23.0), ("poor", 150.0),
                                                              ("rich", 100.0, 1, 23.0)),
                          note="static; a 150 m poor stretch between rich blocks on opposite sides"),
    "scene5": SceneLayout("scene5", 4, 0.0, 400.0, 1, _blocks(("rich", 100.0, 1, 22.5), ("poor", 120.0),
                                                              ("rich", 100.0, -1, 23.5), ("poor", 80.0)),
                          (Traffic("van", 1, 3.0, CRUISE), Traffic("van", -1, 7.0, CRUISE)),
                          note="4 lanes; vans beside the ego on both sides"),
}


def check(layout: SceneLayout, rules: Rules = RULES) -> list[str]:
    """The rules ``layout`` breaks (empty: it follows them all)."""
    broken = []

    def inside(value, band, what):
        if not band[0] - 1e-9 <= value <= band[1] + 1e-9:
            broken.append(f"{what} {value:g} outside {band[0]:g}-{band[1]:g}")

    inside(layout.run_length, rules.run_length, "run length")
    inside(layout.lanes, rules.lanes, "lanes")
    if abs(layout.curve_deg) >= 1.0:
        inside(abs(layout.curve_deg), rules.curve_deg, "bend")
    if not 0 < layout.ego_lane < layout.lanes - 1:
        broken.append(f"ego lane {layout.ego_lane} is not a middle lane of {layout.lanes}")
    at = 0.0
    for k, block in enumerate(layout.blocks):
        if abs(block.start - at) > 1e-6:
            broken.append(f"block {k} starts at {block.start:g} m, not where the last ended ({at:g} m)")
        at = block.end
        last = k == len(layout.blocks) - 1  # the last block may be cut by the goal
        if block.kind == "rich":
            if block.side not in (-1, 1):
                broken.append(f"rich block {k}: side {block.side}, not +1 (left) or -1 (right)")
            inside(block.facade, rules.rich_facade, f"rich block {k}: facade distance")
            if not last:
                inside(block.length, rules.rich_length, f"rich block {k}: length")
        elif block.kind == "poor":
            if not last:
                inside(block.length, rules.poor_length, f"poor block {k}: length")
        else:
            broken.append(f"block {k}: kind {block.kind!r}, not rich or poor")
        if k and block.kind == layout.blocks[k - 1].kind == "rich" and block.side == layout.blocks[k - 1].side:
            broken.append(f"blocks {k - 1} and {k}: two rich blocks on one side with no poor stretch between")
    rich = [b for b in layout.blocks if b.kind == "rich"]
    if rules.lone and (len(layout.blocks) != 1 or len(rich) != 1):
        broken.append(f"{len(layout.blocks)} blocks: a lone world is one rich block along the whole run")
    if not rich or rich[0].start > 0.6 * layout.run_length + 1e-6:
        broken.append("no rich block starts within the first 60 % of the run")
    if at < layout.run_length:
        broken.append(f"the blocks end at {at:g} m, before the goal ({layout.run_length:g} m)")
    if layout.traffic:
        inside(len(layout.traffic), rules.vans, "vans")
        for t in layout.traffic:
            if t.type != "van" or abs(t.lane) != 1 or abs(t.speed - CRUISE) > 1e-9 or t.keep_right:
                broken.append(f"traffic {t}: not a van at the cruise speed in a lane next to the ego's")
            inside(t.gap, rules.van_gap, "van gap")
        if rich and rules.vans_between and not any(t.lane == rich[0].side for t in layout.traffic):
            broken.append("no van between the ego and the first rich block")
        if rich and not rules.vans_between and any(t.lane == rich[0].side for t in layout.traffic):
            broken.append("a van between the ego and the first rich block (these rules keep them beside it)")
        for k, a in enumerate(layout.traffic):  # every pair, however many vans a layout has
            if any(a.lane == b.lane and abs(a.gap - b.gap) < 9.0 for b in layout.traffic[k + 1:]):
                broken.append(f"traffic {k}: another van in its lane less than 9 m away")
    return broken


def draw(seed: int, index: int, rules: Rules = RULES) -> SceneLayout:
    """Scene ``index`` of the family ``seed``: everything from ``default_rng([seed, index])``."""
    rng = np.random.default_rng([seed, index])
    lanes = int(rng.integers(rules.lanes[0], rules.lanes[1] + 1))
    ego_lane = int(rng.integers(1, lanes - 1))
    curve = 0.0 if rng.uniform() < 0.5 else float(rng.choice([-1, 1]) * rng.uniform(*rules.curve_deg))
    run_length = float(rng.uniform(*rules.run_length))
    blocks: list[Block] = []
    at, side = 0.0, int(rng.choice([-1, 1]))
    first_poor = min(rules.poor_length[1], 0.6 * run_length)  # a rich block starts within 60 % of the run
    kind = "rich" if rng.uniform() < 0.5 or first_poor < rules.poor_length[0] else "poor"
    if rules.lone:
        blocks.append(Block("rich", 0.0, round(run_length, 1), side, round(float(rng.uniform(*rules.rich_facade)), 1)))
        at = run_length
    while at < run_length:
        if kind == "poor" and not blocks:
            blocks.append(Block("poor", 0.0, round(float(rng.uniform(rules.poor_length[0], first_poor)), 1)))
            kind = "rich"
        elif kind == "rich":
            length = float(rng.uniform(*rules.rich_length))
            blocks.append(Block("rich", round(at, 1), round(length, 1), side,
                                round(float(rng.uniform(*rules.rich_facade)), 1)))
            side = side if rng.uniform() < 0.5 else -side  # the next rich block: the same side or the other
            kind = "poor"
        else:
            length = float(rng.uniform(*rules.poor_length))
            blocks.append(Block("poor", round(at, 1), round(length, 1)))
            kind = "rich"
        at = blocks[-1].end
    traffic: list[Traffic] = []
    if rng.uniform() < rules.dynamic:
        rich = next((b for b in blocks if b.kind == "rich"), None)
        first = rich.side if rich else int(rng.choice([-1, 1]))
        first = first if rules.vans_between else -first
        traffic.append(Traffic("van", first, round(float(rng.uniform(*rules.van_gap)), 1), CRUISE))
        if rng.uniform() < 0.5:
            gap = round(float(rng.uniform(*rules.van_gap)), 1)
            if rules.vans_between:
                traffic.append(Traffic("van", -first, gap, CRUISE))
            elif abs(gap - traffic[0].gap) >= 9.0:  # the same lane, away from the features
                traffic.append(Traffic("van", first, gap, CRUISE))
    layout = SceneLayout(f"g{index:03d}", lanes, round(curve, 1), round(run_length, 1), ego_lane, tuple(blocks),
                         tuple(traffic), seed, index)
    broken = check(layout, rules)
    if broken:  # the draw is the rules', so this is a bug, not bad input
        raise AssertionError(f"{layout.name} of family seed {seed} breaks the rules: {'; '.join(broken)}")
    return layout


def write(layout: SceneLayout, folder: Path, netconvert: str, rules: Rules = RULES,
          sumocfg: Path | None = None) -> Path:
    """The scene's files in ``folder`` (``<name>.nod/.edg/.net/.poly.xml``) and its
    ``.sumocfg`` and ``.rou.xml`` (in ``folder`` too unless ``sumocfg`` names another
    place); returns the .sumocfg. Refuses a layout that breaks the rules."""
    broken = check(layout, rules)
    if broken:
        raise LadfnError(f"{layout.name}: breaks the scene rules: {'; '.join(broken)}")
    folder.mkdir(parents=True, exist_ok=True)
    name = layout.name
    length = LEAD_IN + layout.run_length + GOAL_MARGIN + 10.0
    centre = centre_line(length, layout.curve_deg * length / layout.run_length)
    net = write_road(folder, name, centre, layout.lanes, netconvert)
    rng = np.random.default_rng([layout.seed, layout.index, 1])
    (folder / f"{name}.poly.xml").write_text(_world(centre, layout, rules, rng))
    sumocfg = sumocfg or folder / f"{name}.sumocfg"
    route = list(authoring.read_net(net).getEdges())
    authoring.write_scenario(sumocfg, net, [folder / f"{name}.poly.xml"], route, layout.run_length,
                             list(layout.traffic), CRUISE, layout.ego_lane, depart=LEAD_IN,
                             comment=layout.describe() + (f" {layout.note}" if layout.note else ""))
    return sumocfg


def _world(centre: np.ndarray, layout: SceneLayout, rules: Rules, rng: np.random.Generator) -> str:
    """Rich blocks: a row of buildings along their side, facades at the block's distance
    (each building's own within 1 m of it, inside the band); everywhere else, both sides:
    trees far apart (poor), but in a lone world (``rules.lone``) nothing. Arc lengths of the
    blocks count from the ego's start."""
    line = Polyline(centre)
    lines: list[str] = []
    end = line.length

    def rich_at(along: float, side: int) -> bool:
        return any(b.kind == "rich" and b.side == side and b.start <= along - LEAD_IN < b.end for b in layout.blocks)

    for block in layout.blocks:
        if block.kind != "rich":
            continue
        at = LEAD_IN + block.start + float(rng.uniform(0.0, 3.0))
        stop = min(LEAD_IN + block.end, end - 5.0)
        while at < stop - 8.0:
            frontage = min(float(rng.uniform(10.0, 18.0)), stop - at)
            depth = float(rng.uniform(10.0, 14.0))
            facade = float(np.clip(block.facade + rng.uniform(-1.0, 1.0), *rules.rich_facade))
            front = np.linspace(at, at + frontage, max(2, int(frontage / 2.0) + 1))  # following a bend
            corners = list(line.beside(front, block.side * facade))
            corners += list(line.beside(front[::-1], block.side * (facade + depth)))
            lines.append(building_poly(f"b{len(lines)}", corners, rng.uniform(8.0, 22.0)))
            at += frontage + float(rng.uniform(2.0, 5.0))
    for side in () if rules.lone else (1, -1):  # a lone world has its facade row and nothing else
        along = float(rng.uniform(0.0, rules.poor_tree_spacing[0]))
        while along < end:
            if not rich_at(along, side):
                (x, y), = line.beside(along, side * float(rng.uniform(*rules.poor_trees)))
                lines.append(f'    <poi id="t{len(lines)}" type="tree" color="0.1,0.5,0.1" x="{x:.2f}" y="{y:.2f}"/>\n')
            along += float(rng.uniform(*rules.poor_tree_spacing))
    return ('<?xml version="1.0" encoding="UTF-8"?>\n<!-- written by ladfn_sumo.scenes.rules: '
            f'{layout.describe().replace("--", "-")} -->\n<additional>\n' + "".join(lines) + "</additional>\n")
