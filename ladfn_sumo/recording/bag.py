"""A recording as a ROS 2 bag (rosbag2, sqlite3; written by ``rosbags``, no ROS install),
what the LOAM family (A-LOAM, LIO-SAM, FAST-LIO) replays:

=================  ==========================  ============================================
topic              type                        content
=================  ==========================  ============================================
/velodyne_points   sensor_msgs/PointCloud2     a sweep, frame ``velodyne``; fields x y z
                                               intensity (float32, intensity 0), ring
                                               (uint16), label (uint8), time (float32, [s]
                                               from the sweep's start = the header stamp)
/imu/data          sensor_msgs/Imu             frame ``imu``; angular rate, specific force;
                                               no orientation (covariance[0] = -1)
/wheel_speeds      sensor_msgs/JointState      frame ``base_link``; velocity: the rear left
                                               and right wheels' rates [rad/s] (the reported
                                               speed over the nominal radius, meta.json)
/ground_truth      nav_msgs/Odometry           the LIDAR's true pose at the sweep's end,
                                               frame ``odom`` (the first sweep's LIDAR
                                               frame), child ``velodyne``
/tf_static         tf2_msgs/TFMessage          velodyne -> imu: the IMU's mount
=================  ==========================  ============================================

ROS times are never negative and the IMU's standstill pre-roll is: the bag's clock is the
run's plus ``EPOCH`` seconds.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from rosbags.rosbag2 import Writer
from rosbags.typesys import Stores, get_typestore
from scipy.spatial.transform import Rotation

EPOCH = 100.0  # [s] bag time = run time + EPOCH
TOPICS = {"points": "/velodyne_points", "imu": "/imu/data", "wheels": "/wheel_speeds", "truth": "/ground_truth",
          "tf": "/tf_static"}
WHEELS = ["rear_left_wheel_joint", "rear_right_wheel_joint"]
POINT = np.dtype({"names": ["x", "y", "z", "intensity", "ring", "label", "time"],
                  "formats": ["<f4", "<f4", "<f4", "<f4", "<u2", "u1", "<f4"],
                  "offsets": [0, 4, 8, 12, 16, 18, 20], "itemsize": 24})


class BagWriter:
    def __init__(self, path: Path) -> None:
        self.store = get_typestore(Stores.ROS2_HUMBLE)
        self.types = self.store.types
        self.writer = Writer(Path(path), version=8)
        self.writer.open()
        kinds = {"points": "sensor_msgs/msg/PointCloud2", "imu": "sensor_msgs/msg/Imu",
                 "wheels": "sensor_msgs/msg/JointState", "truth": "nav_msgs/msg/Odometry",
                 "tf": "tf2_msgs/msg/TFMessage"}
        self.connections = {key: self.writer.add_connection(TOPICS[key], kinds[key], typestore=self.store)
                            for key in kinds}
        self.extrinsic_written = False

    def _stamp(self, t: float):
        ns = int(round((t + EPOCH) * 1e9))
        return self.types["builtin_interfaces/msg/Time"](sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000), ns

    def _header(self, t: float, frame: str):
        stamp, ns = self._stamp(t)
        return self.types["std_msgs/msg/Header"](stamp=stamp, frame_id=frame), ns

    def _write(self, key: str, msg, ns: int) -> None:
        self.writer.write(self.connections[key], ns, self.store.serialize_cdr(msg, msg.__msgtype__))

    def sweep(self, start: float, points: np.ndarray, ring: np.ndarray, label: np.ndarray,
              seconds: np.ndarray) -> None:
        """A sweep begun at ``start`` [s, run clock]; ``seconds`` each point's time from then."""
        t = self.types
        data = np.zeros(len(points), dtype=POINT)
        data["x"], data["y"], data["z"] = points[:, 0], points[:, 1], points[:, 2]
        data["ring"], data["label"], data["time"] = ring, label, seconds
        field = t["sensor_msgs/msg/PointField"]
        fields = [field(name=n, offset=POINT.fields[n][1], datatype=d, count=1) for n, d in
                  (("x", 7), ("y", 7), ("z", 7), ("intensity", 7), ("ring", 4), ("label", 2), ("time", 7))]
        header, ns = self._header(start, "velodyne")
        msg = t["sensor_msgs/msg/PointCloud2"](header=header, height=1, width=len(points), fields=fields,
                                               is_bigendian=False, point_step=POINT.itemsize,
                                               row_step=POINT.itemsize * len(points),
                                               data=np.frombuffer(data.tobytes(), dtype=np.uint8), is_dense=True)
        self._write("points", msg, ns)

    def imu(self, samples) -> None:
        t = self.types
        vector, quat = t["geometry_msgs/msg/Vector3"], t["geometry_msgs/msg/Quaternion"]
        unknown = np.zeros(9)
        unknown[0] = -1.0
        for k in range(len(samples.time)):
            header, ns = self._header(float(samples.time[k]), "imu")
            msg = t["sensor_msgs/msg/Imu"](header=header, orientation=quat(x=0.0, y=0.0, z=0.0, w=1.0),
                                           orientation_covariance=unknown,
                                           angular_velocity=vector(*map(float, samples.gyro[k])),
                                           angular_velocity_covariance=np.zeros(9),
                                           linear_acceleration=vector(*map(float, samples.accel[k])),
                                           linear_acceleration_covariance=np.zeros(9))
            self._write("imu", msg, ns)
        if not self.extrinsic_written:
            self._tf_static(samples.extrinsic, float(samples.time[0]))

    def wheels(self, reports) -> None:
        """Each wheel-speed report as a JointState: the rear wheels' rates [rad/s] (the
        reported speed over the nominal radius), as ROS drivers publish wheel encoders."""
        t = self.types
        for k in range(len(reports.time)):
            header, ns = self._header(float(reports.time[k]), "base_link")
            msg = t["sensor_msgs/msg/JointState"](header=header, name=WHEELS, position=np.zeros(0),
                                                  velocity=np.asarray(reports.speed[k] / reports.radius, dtype=float),
                                                  effort=np.zeros(0))
            self._write("wheels", msg, ns)

    def _tf_static(self, extrinsic: np.ndarray, t0: float) -> None:
        t = self.types
        header, ns = self._header(t0, "velodyne")
        transform = t["geometry_msgs/msg/TransformStamped"](header=header, child_frame_id="imu",
                                                            transform=self._transform(extrinsic))
        self._write("tf", t["tf2_msgs/msg/TFMessage"](transforms=[transform]), ns)
        self.extrinsic_written = True

    def _transform(self, pose: np.ndarray):
        t = self.types
        x, y, z, w = Rotation.from_matrix(pose[:3, :3]).as_quat()
        return t["geometry_msgs/msg/Transform"](translation=t["geometry_msgs/msg/Vector3"](*map(float, pose[:3, 3])),
                                                rotation=t["geometry_msgs/msg/Quaternion"](x=x, y=y, z=z, w=w))

    def truth(self, end: float, pose: np.ndarray) -> None:
        t = self.types
        x, y, z, w = Rotation.from_matrix(pose[:3, :3]).as_quat()
        point = t["geometry_msgs/msg/Point"](*map(float, pose[:3, 3]))
        rotation = t["geometry_msgs/msg/Quaternion"](x=x, y=y, z=z, w=w)
        header, ns = self._header(end, "odom")
        msg = t["nav_msgs/msg/Odometry"](
            header=header, child_frame_id="velodyne",
            pose=t["geometry_msgs/msg/PoseWithCovariance"](pose=t["geometry_msgs/msg/Pose"](position=point,
                                                                                           orientation=rotation),
                                                           covariance=np.zeros(36)),
            twist=t["geometry_msgs/msg/TwistWithCovariance"](
                twist=t["geometry_msgs/msg/Twist"](linear=t["geometry_msgs/msg/Vector3"](0.0, 0.0, 0.0),
                                                   angular=t["geometry_msgs/msg/Vector3"](0.0, 0.0, 0.0)),
                covariance=np.zeros(36)))
        self._write("truth", msg, ns)

    def close(self) -> None:
        self.writer.close()
