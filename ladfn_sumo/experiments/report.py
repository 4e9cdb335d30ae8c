"""The results folder of a run: effective config, trajectories, metrics, plots, map.

Everything is written into a hidden staging folder beside ``out`` first and moved into
place only when all of it exists, ``metrics.json`` last: a run that fails leaves no
half-written results, and an earlier run's files are replaced only by complete ones.
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ladfn_sumo.errors import held_signals  # noqa: E402

with held_signals():  # errors.held_signals: its initialisation must not be cut
    import open3d as o3d  # noqa: E402

from ladfn_sumo.experiments.outputs import tum_text  # noqa: E402
from ladfn_sumo.experiments.plots import _fill, draw_layout  # noqa: E402
from ladfn_sumo.metrics import drift_over_time, path_length  # noqa: E402

FILES = ("config.yaml", "inputs.json", "gt.tum", "est.tum", "trace.csv", "trajectory.png", "drift.png", "map.ply",
         "timing.json", "metrics.json")


def write_results(out: Path, result, config_text: str, inputs: dict) -> Path:
    """``inputs``: the run's provenance (``provenance.run_inputs``), ``inputs.json``."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name}."))
    try:
        (stage / "config.yaml").write_text(config_text)
        (stage / "inputs.json").write_text(json.dumps(inputs, indent=2, sort_keys=True) + "\n")
        (stage / "gt.tum").write_text(tum_text(result.times, result.gt))
        (stage / "est.tum").write_text(tum_text(result.times, result.est))
        judged = tuple(f"est_{name}.tum" for name in result.judges)  # a judging estimator's trajectory each
        for name, poses in result.judges.items():
            (stage / f"est_{name}.tum").write_text(tum_text(result.times, poses))
        write_trace(stage / "trace.csv", result.trace)
        trajectory_plot(stage / "trajectory.png", result)
        drift_plot(stage / "drift.png", result)
        cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(result.map_points))
        o3d.io.write_point_cloud(str(stage / "map.ply"), cloud)
        timing = {k: round(v, 4) for k, v in result.timing.items()}
        if result.work:  # the estimator's counted work beside the wall times it cost
            timing["odometry_work"] = result.work
        (stage / "timing.json").write_text(json.dumps(timing, indent=2) + "\n")
        (stage / "metrics.json").write_text(json.dumps(result.metrics, indent=2, sort_keys=True) + "\n")
        _commit(stage, out, FILES[:-1] + judged + FILES[-1:])
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    return out


def write_files(out: Path, files: dict[str, bytes]) -> Path:
    """A results folder from its files' bytes (a run made elsewhere), staged and moved as
    ``write_results`` does."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(dir=out.parent, prefix=f".{out.name}."))
    try:
        for name, data in files.items():
            (stage / name).write_bytes(data)
        _commit(stage, out, sorted(files, key=lambda name: name == "metrics.json"))
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    return out


def _commit(stage: Path, out: Path, names) -> None:
    """Move the staged files into ``out``, with Ctrl-C and SIGTERM held back until all are
    there: an interrupted run leaves either the earlier folder or the new one, never a mix."""
    with held_signals():
        out.mkdir(exist_ok=True)
        for name in names:  # metrics.json last: its presence means the folder is complete
            os.replace(stage / name, out / name)


def write_trace(path: Path, trace: dict[str, np.ndarray]) -> None:
    """trace.csv: a header of column names (loop.TRACE says what each is), a row a tick,
    four decimals; empty where a value was not measured (no vehicle near: no gap)."""
    names = list(trace)
    rows = np.column_stack([trace[n] for n in names]) if names else np.zeros((0, 0))
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(names)
        writer.writerows(["" if not np.isfinite(v) else f"{v:.4f}" for v in row] for row in rows)


def trajectory_plot(path: Path, result) -> None:
    """Estimated vs true ego path over the world's top view; feature-rich structure in
    green (as the paper's Fig. 6), traffic tracks in orange, the junctions the route
    crosses dotted."""
    fig, ax = plt.subplots(figsize=(12, 5.5), layout="constrained")
    layout = result.layout
    draw_layout(ax, layout, structure_colour="#8fd18b")
    for area in layout.vegetation:
        _fill(ax, area, facecolor="#8fd18b", edgecolor="none", alpha=0.5, zorder=0)
    for area in result.junctions:  # the junctions the route crosses: their whole area is drivable
        _fill(ax, area, facecolor="#a9a9a9", edgecolor="#333333", linewidth=0.8, hatch="..", zorder=1)
    for track in result.traffic.values():
        xy = np.asarray(track)
        ax.plot(xy[:, 0], xy[:, 1], color="#ff9f1c", lw=1.0, alpha=0.8, zorder=2)
    ax.plot(result.gt_xy[:, 0], result.gt_xy[:, 1], color="k", lw=1.6, label="ground truth", zorder=3)
    ax.plot(result.est_xy[:, 0], result.est_xy[:, 1], color="#d62728", lw=1.4, label="odometry estimate", zorder=4)
    both = np.vstack([result.gt_xy, result.est_xy])
    low, high = both.min(axis=0) - 25, both.max(axis=0) + 25
    ax.set_xlim(low[0], high[0])
    ax.set_ylim(low[1], high[1])
    ax.set_aspect("equal")
    m = result.metrics
    ax.set_title(f"{m['scene']} — {m['method']}{' + F' if m['filter'] else ''}, {m['odometry']}, "
                 f"{m['lidar_range_m']:g} m LIDAR, seed {m['seed']}: avg drift {m['avg_drift_m']:.2f} m, "
                 f"final {m['final_drift_m']:.2f} m, yaw {m['yaw_offset_deg']:.2f}°, end: {m['end_reason']}")
    ax.plot([], [], color="#ff9f1c", label="traffic")
    fig.legend(loc="outside lower center", ncol=3, fontsize=8)  # below the axes: never over the path
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    fig.savefig(path, dpi=120)
    plt.close(fig)


def drift_plot(path: Path, result) -> None:
    distance, drift = path_length(result.gt), drift_over_time(result.gt, result.est)
    fig, ax = plt.subplots(figsize=(7, 3.5))
    ax.plot(distance, drift, color="#d62728")
    ax.set_xlabel("distance travelled [m]")
    ax.set_ylabel("xy drift [m]")
    ax.grid(alpha=0.3)
    ax.set_title("odometry drift over distance")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
