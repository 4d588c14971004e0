"""Node ``scene``: the platform's pose and the sea -> /scene/markers, the run's 3D scene, at ``rate_hz``.

Parameters: :class:`~shipvib_control.scene.config.SceneConfig`. At each /platform/pose whose stamp is a whole
multiple of 1 / rate_hz (sim time) it publishes one MarkerArray stamped with that time, built from that
pose and that sample's /waves/elevation only (``gather``), with the latched /ship/hull_box and
/ship/hull_points. Whether it waits for the sea is ``waves`` (configuration, not who is on the graph now): a
replay has no sea, and the launcher gives its scene ``waves: false``. The per-sample topics are taken raw: a
sample that is not due costs a stamp read and a count, not a decode. /shipvib/run_complete tells the scene
that no elevation comes after the run's last sample (or at all, if none came).
"""

from __future__ import annotations

import numpy as np
from geometry_msgs.msg import PoseStamped
from rclpy.node import Node
from std_msgs.msg import Float64MultiArray, UInt64
from visualization_msgs.msg import MarkerArray

from shipvib_common import contract
from shipvib_common.manifest import node_name
from shipvib_common.multiarray import table_of
from shipvib_common.node_main import run_node
from shipvib_common.parameters import declare_config
from shipvib_common.qos import DATA_QOS, LATCHED_QOS
from shipvib_control.scene import messages
from shipvib_control.scene.config import SceneConfig
from shipvib_control.scene.gather import SampleGather
from shipvib_control.scene.markers import SceneShapes
from shipvib_platform.geometry import emotion_1500


class SceneNode(Node):
    """Wiring: poses and the sea in (raw), paired by sample; at the due poses, the scene's markers out."""

    def __init__(self, **node_kwargs) -> None:
        super().__init__(node_name(__name__), **node_kwargs)
        self.config = config = declare_config(self, SceneConfig)
        self.shapes = SceneShapes(emotion_1500().geometry)
        self.markers = messages.MarkerMessages()
        self.pub = self.create_publisher(MarkerArray, contract.SCENE_MARKERS, DATA_QOS)
        self.gather = SampleGather(config, messages.platform_of, messages.eta_of if config.waves else None,
                                   DATA_QOS.depth, self.on_sample, self.get_logger().warning)
        self.create_subscription(PoseStamped, contract.PLATFORM_POSE, self.gather.pose, DATA_QOS, raw=True)
        if config.waves:
            self.create_subscription(Float64MultiArray, contract.WAVE_ELEVATION, self.gather.elevation, DATA_QOS,
                                     raw=True)
            self.create_subscription(UInt64, contract.RUN_COMPLETE, lambda msg: self.gather.waves_end(msg.data),
                                     LATCHED_QOS)
        self.create_subscription(Float64MultiArray, contract.HULL_BOX, self.on_hull_box, LATCHED_QOS)
        self.create_subscription(Float64MultiArray, contract.HULL_POINTS, self.on_hull_points, LATCHED_QOS)

    def on_hull_box(self, msg: Float64MultiArray) -> None:
        """The ship's box hull (latched): length, beam, height, KG."""
        self.shapes.set_hull_box(table_of(msg, contract.HULL_BOX_FIELDS)[:, 0])

    def on_hull_points(self, msg: Float64MultiArray) -> None:
        """Where the sea is sampled (latched): x, y of the hull points."""
        self.shapes.set_hull_points(table_of(msg, contract.HULL_POINT_FIELDS))

    def on_sample(self, t_ns: int, platform: tuple[np.ndarray, np.ndarray], eta_m: np.ndarray | None) -> None:
        """A due sample's pose and sea (or None): publish its scene, every marker stamped ``t_ns``."""
        self.pub.publish(self.markers.array(self.shapes.shapes(platform, eta_m), t_ns))


def main(args: list[str] | None = None) -> int:
    """Run the scene node until Ctrl-C."""
    return run_node(SceneNode, args)


if __name__ == "__main__":
    raise SystemExit(main())
