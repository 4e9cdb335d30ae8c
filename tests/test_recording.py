"""A run's recording read back with the field's own readers: KISS-ICP's generic loader and
its pipeline (which must register the sweeps as this project's ``kiss`` backend did in the
loop), evo's KITTI and TUM readers (which must return the run's ``gt.tum``), and the IMU
samples; a recording into a folder that holds something is refused before anything runs."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import ROOT, routes, straight_network, write_sumocfg

from ladfn_sumo.experiments.outputs import read_tum
from ladfn_sumo.metrics import drift_metrics
from ladfn_sumo.recording.replay import replay
from ladfn_sumo.run import main as run_main


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """A 30 m run (Vanilla Stanley, loam with the IMU: the defaults) on a road between buildings, recorded."""
    tmp = tmp_path_factory.mktemp("rec")
    straight_network(tmp, length=120.0)
    routes(tmp, "", run_length=30.0)
    (tmp / "p.poly.xml").write_text(
        "<additional>"
        + "".join(f'<poly id="b{k}" type="building" shape="{x},10 {x + 12},10 {x + 12},22 {x},22">'
                  f'<param key="height" value="{10 + 3 * k}"/></poly>' for k, x in enumerate(range(0, 110, 18)))
        + "".join(f'<poly id="c{k}" type="building" shape="{x},-14 {x + 9},-14 {x + 9},-24 {x},-24"/>'
                  for k, x in enumerate(range(5, 110, 15)))
        + "</additional>")
    scene = write_sumocfg(tmp, "n.net.xml", "r.rou.xml", "p.poly.xml")
    run_main([str(scene), "--method", "stanley", "--out", str(tmp / "run"),
              "--record", str(tmp / "rec"), "--quiet"])
    return tmp


def test_the_recording_holds_every_sweep_in_each_format(recorded):
    rec, run = recorded / "rec", recorded / "run"
    metrics = json.loads((run / "metrics.json").read_text())
    meta = json.loads((rec / "meta.json").read_text())
    assert meta["sweeps"] == metrics["ticks"] and not list(recorded.glob(".rec.*"))  # no staging left
    from kiss_icp.datasets.generic import GenericDataset

    sweeps = GenericDataset(rec / "sweeps")
    assert len(sweeps) == meta["sweeps"]
    for k in (0, len(sweeps) // 2, len(sweeps) - 1):
        points, stamps = sweeps[k]
        kitti = np.fromfile(rec / "velodyne" / f"{k:06d}.bin", dtype=np.float32).reshape(-1, 4)
        assert len(points) == len(stamps) == len(kitti) > 1000
        np.testing.assert_allclose(points, kitti[:, :3], atol=1e-5)
        assert 0.0 <= stamps.min() and stamps.max() < meta["sweep_period_s"]  # seconds from the sweep's start
        assert np.all(np.linalg.norm(points, axis=1) <= meta["lidar"]["range"] + 1e-6)
    imu = np.loadtxt(rec / "imu.csv", delimiter=",", skiprows=1)
    assert np.all(np.diff(imu[:, 0]) > 0) and imu[0, 0] < 0.0 and imu[0, 7] == 1.0  # the standstill pre-roll first
    assert np.median(np.diff(imu[:, 0])) <= 0.01  # >= 100 Hz
    assert abs(np.median(imu[imu[:, 7] == 1, 6]) - 9.81) < 0.2  # at rest: +g up, the IMU's z
    wheels = np.loadtxt(rec / "wheels.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(np.diff(wheels[:, 0]), 0.02, atol=1e-9)  # 50 Hz from the start
    assert wheels[-1, 0] == pytest.approx(metrics["ticks"] * meta["sweep_period_s"], abs=1e-6)
    times, gt = read_tum(run / "gt.tum")  # the sensor's true speed on this straight road: the car's
    truth = np.interp(wheels[:, 0], times[1:], np.linalg.norm(np.diff(gt[:, :2, 3], axis=0), axis=1) / np.diff(times))
    moving = truth > 3.0
    ratio = wheels[moving, 1:].mean(axis=1) / truth[moving]
    assert 0.97 < np.median(ratio) < 1.03  # the radius error a car does not know: 0.5 % a sigma
    assert meta["wheels"]["radius_m"] == 0.31 and meta["wheels"]["track_m"] == 1.6


def test_evo_reads_the_kitti_and_tum_poses_as_the_runs_ground_truth(recorded):
    from evo.tools import file_interface

    times, gt = read_tum(recorded / "run" / "gt.tum")
    kitti = file_interface.read_kitti_poses_file(str(recorded / "rec" / "poses.txt"))
    tum = file_interface.read_tum_trajectory_file(str(recorded / "rec" / "gt.tum"))
    assert kitti.num_poses == tum.num_poses == len(gt)
    np.testing.assert_allclose(np.array(kitti.poses_se3), gt, atol=1e-6)
    np.testing.assert_allclose(np.array(tum.poses_se3), gt, atol=1e-6)
    np.testing.assert_allclose(tum.timestamps, times, atol=1e-6)
    np.testing.assert_allclose(np.loadtxt(recorded / "rec" / "times.txt"), times, atol=1e-6)


def test_kiss_icps_own_pipeline_on_the_recording_gives_the_kiss_backends_trajectory(recorded, tmp_path):
    rec = recorded / "rec"
    pipeline = str(Path(sys.executable).parent / "kiss_icp_pipeline")  # the command-line client itself
    done = subprocess.run([pipeline, "--config", str(rec / "kiss_icp.yaml"), str(rec / "sweeps")],
                          capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stderr[-2000:]
    theirs = np.load(tmp_path / "results" / "latest" / "sweeps_poses.npy")
    _, ours, truth = replay(rec, "kiss")
    np.testing.assert_allclose(theirs, ours, atol=1e-9)  # the same sweeps and settings: the same poses
    moved = drift_metrics(truth, ours).distance_m
    assert np.linalg.norm(ours[-1][:2, 3]) == pytest.approx(moved, rel=0.1)  # it followed the drive


def test_a_replay_with_the_runs_estimator_gives_the_runs_estimate(recorded):
    times, poses, truth = replay(recorded / "rec", "loam")  # the run's: the default
    run_times, est = read_tum(recorded / "run" / "est.tum")
    _, gt = read_tum(recorded / "run" / "gt.tum")
    np.testing.assert_allclose(times, run_times, atol=1e-9)
    np.testing.assert_allclose(truth, gt, atol=1e-6)
    np.testing.assert_allclose(poses, est, atol=1e-6)


def test_a_recording_into_a_folder_that_holds_something_is_refused_first(recorded, tmp_path):
    full = tmp_path / "full"
    full.mkdir()
    (full / "keep.txt").write_text("mine")
    done = subprocess.run([sys.executable, "-m", "ladfn_sumo.run", str(next(recorded.glob("*.sumocfg"))),
                           "--record", str(full), "--out", str(tmp_path / "out"), "--quiet"],
                          capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 2 and "--record" in done.stderr and "Traceback" not in done.stderr, done.stderr
    assert (full / "keep.txt").read_text() == "mine" and sorted(p.name for p in full.iterdir()) == ["keep.txt"]
    assert not (tmp_path / "out").exists()
    from ladfn_sumo.errors import OutputError
    from ladfn_sumo.recording import check_record

    with pytest.raises(OutputError, match="keep.txt is a file"):
        check_record(full / "keep.txt" / "rec")  # under a file: refused before the run, not a traceback after it


def test_the_replay_tool_registers_a_recording_and_refuses_a_folder_that_is_not_one(recorded, tmp_path):
    tool = str(ROOT / "tools" / "replay.py")
    done = subprocess.run([sys.executable, tool, str(recorded / "rec"), "--estimators", "loam", "--out",
                           str(tmp_path / "replayed")], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "loam       average drift" in done.stdout and "over 30 m" in done.stdout
    times, poses = read_tum(tmp_path / "replayed" / "loam.tum")
    assert len(times) == json.loads((recorded / "rec" / "meta.json").read_text())["sweeps"]
    wrong = subprocess.run([sys.executable, tool, str(recorded / "run")], capture_output=True, text=True)
    assert wrong.returncode == 2 and "not a recording" in wrong.stderr and "Traceback" not in wrong.stderr


def test_the_bag_reads_back_with_rosbags_and_evo(recorded):
    from evo.tools import file_interface
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore

    rec = recorded / "rec"
    meta = json.loads((rec / "meta.json").read_text())
    offset, topics = meta["bag"]["clock_offset_s"], meta["bag"]["topics"]
    store = get_typestore(Stores.ROS2_HUMBLE)
    times, gt = read_tum(recorded / "run" / "gt.tum")
    with Reader(rec / "bag") as reader:
        counts = {c.topic: c.msgcount for c in reader.connections}
        assert counts[topics["points"]] == counts[topics["truth"]] == meta["sweeps"]
        assert counts[topics["imu"]] == len(np.loadtxt(rec / "imu.csv", delimiter=",", skiprows=1))
        wheels = np.loadtxt(rec / "wheels.csv", delimiter=",", skiprows=1)
        assert counts[topics["wheels"]] == len(wheels)
        joints = [c for c in reader.connections if c.topic == topics["wheels"]]
        for k, (connection, _, raw) in enumerate(reader.messages(connections=joints)):
            if k == 40:
                msg = store.deserialize_cdr(raw, connection.msgtype)
                assert list(msg.name) == ["rear_left_wheel_joint", "rear_right_wheel_joint"]
                np.testing.assert_allclose(msg.velocity * meta["wheels"]["radius_m"], wheels[40, 1:], rtol=1e-12)
                stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9 - offset
                assert stamp == pytest.approx(wheels[40, 0], abs=1e-6)
        clouds = [c for c in reader.connections if c.topic == topics["points"]]
        for k, (connection, _, raw) in enumerate(reader.messages(connections=clouds)):
            if k == 3:
                msg = store.deserialize_cdr(raw, connection.msgtype)
                names = {f.name: (f.offset, f.datatype) for f in msg.fields}
                layout = np.dtype({"names": ["x", "y", "z", "ring", "time"],
                                   "formats": ["<f4", "<f4", "<f4", "<u2", "<f4"],
                                   "offsets": [names[n][0] for n in ("x", "y", "z", "ring", "time")],
                                   "itemsize": msg.point_step})
                points = np.frombuffer(msg.data.tobytes(), dtype=layout)
                kitti = np.fromfile(rec / "velodyne" / "000003.bin", dtype=np.float32).reshape(-1, 4)
                np.testing.assert_array_equal(np.column_stack([points["x"], points["y"], points["z"]]), kitti[:, :3])
                stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9 - offset
                assert stamp == pytest.approx(times[3] - meta["sweep_period_s"], abs=1e-6)
                assert msg.header.frame_id == "velodyne"
                assert points["time"].max() < meta["sweep_period_s"] and points["ring"].max() == 15
        truth = file_interface.read_bag_trajectory(reader, topics["truth"])  # what evo_traj bag2 reads
    np.testing.assert_allclose(truth.timestamps - offset, times, atol=1e-6)
    np.testing.assert_allclose(np.array(truth.poses_se3), gt, atol=1e-6)


def test_the_rerun_view_holds_the_run_on_its_timeline(recorded):
    rec = recorded / "rec"
    rerun = str(Path(sys.executable).parent / "rerun")  # the SDK's own CLI, installed beside this Python
    assert subprocess.run([rerun, "rrd", "verify", str(rec / "run.rrd")], capture_output=True).returncode == 0
    printed = subprocess.run([rerun, "rrd", "print", str(rec / "run.rrd")], capture_output=True, text=True).stdout
    rows = {}
    for line in printed.splitlines():  # "Chunk(...) with N rows (...) - /world/sweep - data columns: [...]"
        if line.startswith("Chunk(") and " - /world/" in line:
            entity = line.split(" - ")[1]
            rows[entity] = rows.get(entity, 0) + int(line.split(" with ")[1].split()[0])
    sweeps = json.loads((rec / "meta.json").read_text())["sweeps"]
    for entity in ("/world/sweep", "/world/truth", "/world/estimate", "/world/ego", "/world/plan"):
        assert rows.get(entity) == sweeps, (entity, rows)
    assert 0 < rows["/world/map"] <= sweeps // 10 + 1


def test_a_recording_that_does_not_finish_leaves_nothing(tmp_path):
    from ladfn_sumo.recording import Recording
    from ladfn_sumo.sensor.lidar import LidarConfig

    recording = Recording(tmp_path / "rec", LidarConfig(), {"scene": "x"})
    assert len(list(tmp_path.iterdir())) == 1  # its staging folder
    recording.discard()  # what the loop does when the run fails or is interrupted
    assert not list(tmp_path.iterdir())
