"""Which topics and frames of a recorded bag carry what ``ateks replay`` needs.

The defaults are the names ATEKS writes (:mod:`ateks.ros.bag_out`); a bag from another program
names its own in a small YAML file, checked like every other input (``file:line:column``). This
module needs no rosbags, so ``ateks schema`` knows the file without the ``ros`` extra.
"""

from __future__ import annotations

from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field

from ateks.files.yamlsource import load_yaml, validate

#: Frame names of the bags ATEKS writes (REP 105 and the usual depth-camera driver names).
MAP, ODOM, BASE, CAMERA = "map", "odom", "base_link", "camera_depth_optical_frame"


class Frames(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    map: str = Field(MAP, description="the fixed frame the pose is given in")
    odom: str = Field(ODOM, description="the odometry frame")
    base: str = Field(BASE, description="the chair's frame (REP 105 base_link)")
    camera: str = Field(CAMERA, description="the depth camera's optical frame")


class TopicMap(BaseModel):
    """Topic and frame names of a bag; ``null`` where the bag has no such topic."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    depth: str | None = Field("/camera/depth/image_raw",
                              description="sensor_msgs/Image, 32FC1 [m] or 16UC1 [mm]")  # fmt: skip
    camera_info: str = Field("/camera/depth/camera_info",
                             description="sensor_msgs/CameraInfo of the depth images")  # fmt: skip
    points: str | None = Field(None, description="sensor_msgs/PointCloud2 in the camera frame, "
                               "read when depth is null")  # fmt: skip
    odom: str = Field("/odom", description="nav_msgs/Odometry: the measured v and w (its twist)")
    pose: str | None = Field("/ateks/pose_fix", description="the positioning fix: "
                             "geometry_msgs/Pose2D, PoseStamped or PoseWithCovarianceStamped; "
                             "null: the tf transform from frames.map to frames.base")  # fmt: skip
    tf: str = "/tf"
    tf_static: str = "/tf_static"
    sonar: dict[str, str | None] = Field(default_factory=dict, description="sonar name (the "
                                         "scenario's) -> sensor_msgs/Range topic; unlisted: "
                                         "/sonar/<name>; null: that sonar never hears anything")  # fmt: skip
    truth: str | None = Field("/ground_truth/pose", description="geometry_msgs/PoseStamped of "
                              "the true pose, for metrics; used when the bag has it")  # fmt: skip
    frames: Frames = Frames()
    stale_after: float = Field(0.5, gt=0, description="[s] a pose, odometry or sonar reading "
                               "older than this is missing (pose, odometry: an error; sonar: no "
                               "echo)")  # fmt: skip

    def sonar_topic(self, name: str) -> str | None:
        return self.sonar.get(name, f"/sonar/{name}")


def load_topic_map(path: Path | None) -> TopicMap:
    """The topic map in ``path`` (an InputError with ``file:line:column``), or the defaults."""
    if path is None:
        return TopicMap()
    doc = load_yaml(path)
    if doc.data is None:
        return TopicMap()
    return validate(doc, TopicMap)
