"""Pictures researchers look at before they read numbers: the world from above with a
sweep on it, the sensor's rings from the side, trajectories and drift."""

from __future__ import annotations

from typing import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402
from matplotlib.patches import Polygon as PolygonPatch

from ladfn_sumo.simulation.vehicles import VehicleBox  # noqa: E402
from ladfn_sumo.world.labels import Label  # noqa: E402
from ladfn_sumo.world.parts import Layout  # noqa: E402

LABEL_COLOURS = {
    Label.GROUND: "#a08c6e",
    Label.ROAD: "#5a5a5a",
    Label.SIDEWALK: "#c8a0c8",
    Label.BUILDING: "#3264c8",
    Label.VEGETATION: "#1e9632",
    Label.POLE: "#e6a000",
    Label.VEHICLE: "#e61e1e",
}


def _fill(ax, geometry, **style) -> None:
    for polygon in getattr(geometry, "geoms", [geometry]):
        if polygon.is_empty or polygon.geom_type != "Polygon":
            continue
        ax.add_patch(PolygonPatch(np.asarray(polygon.exterior.coords), closed=True, **style))
        for hole in polygon.interiors:  # in the polygon's own layer: a hole must not paint over what lies above it
            ax.add_patch(PolygonPatch(np.asarray(hole.coords), closed=True, facecolor="white", edgecolor="none",
                                      zorder=style.get("zorder", 1)))  # same layer: drawn in order


def draw_layout(ax, layout: Layout, structure_colour: str = "#7f8fa6") -> None:
    """Road, sidewalks, buildings, vegetation, trees and poles, seen from above."""
    _fill(ax, layout.sidewalk, facecolor="#e4e0e4", edgecolor="none", zorder=0)
    _fill(ax, layout.road, facecolor="#c8c8c8", edgecolor="none", zorder=0)
    for building in layout.buildings:
        _fill(ax, building, facecolor=structure_colour, edgecolor="#333333", linewidth=0.4, zorder=1)
    for area in layout.vegetation:
        _fill(ax, area, facecolor="#b5dcb0", edgecolor="none", alpha=0.6, zorder=0)
    for x, y, r in layout.trees:
        ax.add_patch(Circle((x, y), r, facecolor="#5aa05a", edgecolor="#2d6e2d", alpha=0.7, linewidth=0.4, zorder=1))
    if layout.poles:
        poles = np.asarray(layout.poles)
        ax.scatter(poles[:, 0], poles[:, 1], s=6, c="k", marker="s", zorder=2)


def draw_vehicles(ax, vehicles: Sequence[VehicleBox], ego_id: str | None = None) -> None:
    for v in vehicles:
        c, s = np.cos(v.yaw), np.sin(v.yaw)
        corners = np.array([[1, 1], [1, -1], [-1, -1], [-1, 1]]) * [0.5 * v.length, 0.5 * v.width]
        xy = corners @ np.array([[c, s], [-s, c]]) + [v.x, v.y]
        colour = "#d62728" if v.id == ego_id else "#ff9f1c"
        ax.add_patch(PolygonPatch(xy, closed=True, facecolor=colour, edgecolor="k", linewidth=0.6, alpha=0.5, zorder=3))


def draw_points(ax, xy: np.ndarray, labels: np.ndarray, size: float = 1.5) -> None:
    colours = np.array([LABEL_COLOURS.get(Label(int(l)), "#000000") for l in range(8)])
    ax.scatter(xy[:, 0], xy[:, 1], s=size, c=colours[labels], linewidths=0, zorder=4)


def label_legend(ax) -> None:
    handles = [plt.Line2D([], [], marker="o", ls="", color=c, label=l.name.lower()) for l, c in LABEL_COLOURS.items()]
    ax.legend(handles=handles, loc="upper right", fontsize=7, markerscale=0.8, framealpha=0.9)


def preview(path, layout: Layout, vehicles: Sequence[VehicleBox], ego_id: str,
            world_points: np.ndarray, sensor_points: np.ndarray, labels: np.ndarray, rings: np.ndarray,
            centre: tuple[float, float], radius: float) -> None:
    """Top view of the world with one sweep coloured by label, and the rings from the side."""
    fig, (top, side) = plt.subplots(2, 1, figsize=(11, 11), gridspec_kw={"height_ratios": [3, 1.3]})
    draw_layout(top, layout)
    draw_vehicles(top, vehicles, ego_id)
    draw_points(top, world_points[:, :2], labels)
    label_legend(top)
    top.set_xlim(centre[0] - radius, centre[0] + radius)
    top.set_ylim(centre[1] - 0.6 * radius, centre[1] + 0.6 * radius)
    top.set_aspect("equal")
    top.set_title(f"top view: one sweep, {len(labels)} returns, coloured by label")
    top.set_xlabel("x [m] (east)")
    top.set_ylabel("y [m] (north)")
    horizontal = np.hypot(sensor_points[:, 0], sensor_points[:, 1]) * np.sign(sensor_points[:, 0])
    scatter = side.scatter(horizontal, sensor_points[:, 2], s=0.5, c=rings, cmap="turbo", linewidths=0)
    fig.colorbar(scatter, ax=side, label="ring")
    side.set_xlabel("signed horizontal distance [m] (+ ahead, - behind)")
    side.set_ylabel("z in sensor frame [m]")
    side.set_title("side view of the rings")
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


COLLIDED, DEPARTED = "///", "..."  # the comparison's hatches


def _hatch(cell: dict) -> str | None:
    hatch = (COLLIDED if cell["collisions"] else "") + (DEPARTED if cell.get("departures") else "")
    return hatch or None


def comparison_figure(path, summary: dict, methods: Sequence[str], ranges: Sequence[float], title: str = "") -> None:
    """The paper's Fig. 5: a row per scene; average drift, final drift and final yaw offset;
    bars grouped by method, one per LIDAR range, error bars over seeds, hatched where any
    run of the group ended in a collision (///) or left the road (...), both where both;
    ``title`` above (which estimator measured the drift). Writes ``path`` (PNG) and the
    same as PDF."""
    from pathlib import Path

    scenes = sorted({key[0] for key in summary})
    metrics = [("avg_drift_m", "average drift [m]"), ("final_drift_m", "final drift [m]"),
               ("yaw_offset_deg", "final yaw offset [deg]")]
    colours = ["#7b5ea7", "#3b75af", "#ef8636", "#519e3e", "#c53a32", "#8d6ab8"]
    fig, axes = plt.subplots(len(scenes), 3, figsize=(13, 2.6 * len(scenes)), squeeze=False)
    width = 0.8 / max(len(methods), 1)
    for row, scene in enumerate(scenes):
        for col, (metric, label) in enumerate(metrics):
            ax = axes[row, col]
            for k, method in enumerate(methods):
                for j, rng in enumerate(ranges):
                    cell = summary.get((scene, method, float(rng)))
                    if cell is None:
                        continue
                    mean, std = cell[metric]
                    ax.bar(j + (k - 0.5 * (len(methods) - 1)) * width, mean, width, yerr=std, capsize=2,
                           color=colours[k % len(colours)], edgecolor="k", linewidth=0.4,
                           hatch=_hatch(cell), label=method if (j == 0) else None)
            ax.set_xticks(range(len(ranges)))
            ax.set_xticklabels([f"{r:g} m" for r in ranges])
            ax.grid(axis="y", alpha=0.3)
            if row == 0:
                ax.set_title(label)
            if col == 0:
                ax.set_ylabel(scene)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    for hatch, meaning in ((COLLIDED, "a run collided"), (DEPARTED, "a run left the road")):
        handles.append(plt.Rectangle((0, 0), 1, 1, facecolor="white", edgecolor="k", hatch=hatch))
        labels.append(meaning)
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=9)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.04, 1, 0.96 if title else 1))
    fig.savefig(path, dpi=130)
    fig.savefig(Path(path).with_suffix(".pdf"), metadata={"CreationDate": None})  # the same bytes every time
    plt.close(fig)
