"""Scene benchmark: CPU time of the scene node per 100 Hz sample and per MarkerArray built, at its default rate.

``python bench/bench_scene.py [SAMPLES]``; ``main()`` returns the results as a dict. The seed run's inputs
of the scene (the platform's pose, the sea at the 140 hull points, the hull box and points) are serialized
once, then handed to the node in two ways:

- direct: through its own subscription callbacks (raw bytes, as rclpy hands them over): the scene's code;
- spun: published by a feeder node in the same process and delivered by the EventsExecutor, minus the same
  publishing with no scene node: what one more subscriber of the graph's 100 Hz topics costs in all.

A MarkerArray is built and published at every 10th sample (10 Hz of a 100 Hz graph). Prints
``bench <name>: <value> <unit>`` lines: ``scene_cpu_per_sample`` (direct, due and not-due samples together),
``scene_cpu_per_marker_message`` (building and publishing one MarkerArray), ``scene_budget_share`` (of the
10 ms a sample may take at real time), ``scene_spun_cpu_per_sample``; then the cost of a sample that is not due
alone (a node whose only due sample is sample 0, fed the same samples). CPU time (``time.process_time``), not
wall time: the machines are shared. No thresholds.
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

from shipvib_control.graph.domain import domain_environment

os.environ.update(domain_environment(dict(os.environ)))  # a domain of its own, localhost discovery

import rclpy  # noqa: E402
from geometry_msgs.msg import PoseStamped  # noqa: E402
from rclpy.experimental import EventsExecutor  # noqa: E402
from rclpy.node import Node  # noqa: E402
from rclpy.parameter import Parameter  # noqa: E402
from rclpy.serialization import serialize_message  # noqa: E402
from std_msgs.msg import Float64MultiArray  # noqa: E402

from shipvib_common import contract  # noqa: E402
from shipvib_common.multiarray import labelled_table  # noqa: E402
from shipvib_common.pose import pose_stamped  # noqa: E402
from shipvib_common.qos import DATA_QOS, LATCHED_QOS  # noqa: E402
from shipvib_control.scene import messages  # noqa: E402
from shipvib_control.scene.scene_node import SceneNode  # noqa: E402
from shipvib_platform.geometry import emotion_1500  # noqa: E402
from shipvib_ship.config import ShipConfig  # noqa: E402
from shipvib_ship.motion import ShipMotion  # noqa: E402

PERIOD_NS = 10_000_000  # 100 Hz
BUDGET_US = 10_000.0  # one sample period at real time
BATCH = 10  # samples per spun batch (one due, the last): well within the data QoS depth of 100
INPUTS = {contract.WAVE_ELEVATION: Float64MultiArray, contract.PLATFORM_POSE: PoseStamped}
#: A rate whose only due sample in a bench run is sample 0 (1e6 samples apart): the path of a sample not due.
NEVER_DUE_HZ = 1e-4


def inputs(samples: int) -> tuple[list[list[tuple[str, bytes]]], Float64MultiArray, Float64MultiArray]:
    """Each sample's serialized messages in the order the graph publishes them; the hull box and points."""
    geometry = emotion_1500().geometry
    config = ShipConfig()
    x_m, y_m, _ = ShipMotion(config).sample_points()
    rng = np.random.default_rng(0)
    out = []
    for k in range(samples):
        t_ns, t_s = k * PERIOD_NS, k * PERIOD_NS / 1e9
        position = geometry.neutral_position_m + [0.0, 0.0, 0.1 * np.sin(0.5 * t_s)]
        rpy = np.array([0.1 * np.sin(0.6 * t_s), 0.0, 0.0])
        wave = rng.normal(0.0, 0.5, (4, x_m.size))
        out.append([
            (contract.WAVE_ELEVATION, serialize_message(labelled_table(wave, contract.WAVE_FIELDS, "point"))),
            (contract.PLATFORM_POSE, serialize_message(pose_stamped(t_ns, contract.PLATFORM_BASE_FRAME, position,
                                                                    rpy))),
        ])
    box = labelled_table(np.array([[config.length_m], [config.beam_m], [config.height_m], [config.kg_m]]),
                         contract.HULL_BOX_FIELDS, "hull")
    points = labelled_table(np.vstack([x_m, y_m]), contract.HULL_POINT_FIELDS, "point")
    return out, box, points


def _feeder(context) -> tuple[Node, dict]:
    """A node with the graph's publishers of the scene's inputs (the scene awaits what the graph publishes)."""
    feeder = Node("feeder", context=context)
    pubs = {t: feeder.create_publisher(kind, t, DATA_QOS) for t, kind in INPUTS.items()}
    for topic in (contract.HULL_BOX, contract.HULL_POINTS):
        pubs[topic] = feeder.create_publisher(Float64MultiArray, topic, LATCHED_QOS)
    return feeder, pubs


def _feed(node: SceneNode, box, points, samples: list) -> float:
    """CPU [s] of handing the samples to the node's own subscription callbacks, after the latched hull."""
    callbacks = {sub.topic_name: sub.callback for sub in node.subscriptions}
    callbacks[contract.HULL_BOX](box)
    callbacks[contract.HULL_POINTS](points)
    for sample in samples[:BATCH]:  # warm up: first calls, caches
        for topic, raw in sample:
            callbacks[topic](raw)
    start = time.process_time()
    for sample in samples[BATCH:]:
        for topic, raw in sample:
            callbacks[topic](raw)
    return time.process_time() - start


def direct(samples: list, box, points) -> dict:
    """CPU of the scene's callbacks over the samples, of a sample that is not due, and of one MarkerArray."""
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        feeder, _ = _feeder(context)
        node = SceneNode(context=context)
        published = []
        publish = node.pub.publish
        node.pub.publish = lambda msg: (published.append(1), publish(msg))
        cpu_s = _feed(node, box, points, samples)
        n = len(samples) - BATCH
        due = sum(1 for k in range(BATCH, len(samples)) if node.config.due(k * PERIOD_NS))
        assert len(published) == due + 1, (len(published), due)  # every due sample's scene, none other
        # one MarkerArray: a due sample's parts, built and published again and again
        k = len(samples) // 10 * 10 - 10
        parts = dict(samples[k])
        platform = messages.platform_of(parts[contract.PLATFORM_POSE])
        eta = messages.eta_of(parts[contract.WAVE_ELEVATION])
        repeats = 2000
        start = time.process_time()
        for i in range(repeats):
            node.on_sample(k * PERIOD_NS + i * node.config.period_ns, platform, eta)
        build_s = time.process_time() - start
        assert len(published) == due + 1 + repeats
        node.destroy_node()
        # the same samples to a node for which only sample 0 is due: the path of a sample that is not due
        never = SceneNode(context=context, parameter_overrides=[Parameter("rate_hz", value=NEVER_DUE_HZ)])
        never_published = []
        never.pub.publish = never_published.append
        not_due_s = _feed(never, box, points, samples)
        assert len(never_published) == 1  # sample 0's, in the warm-up
        never.destroy_node()
        feeder.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
    return {"samples": n, "due": due, "us_per_sample": 1e6 * cpu_s / n,
            "us_per_not_due_sample": 1e6 * not_due_s / n, "us_per_marker_message": 1e6 * build_s / repeats}


def batches(samples: list) -> list[list]:
    """Sample 0, then batches of :data:`BATCH` samples ending on a due one: every sample from sample 0, as the
    scene counts the elevations from there."""
    return [samples[:1]] + [samples[first:first + BATCH] for first in range(1, len(samples) - BATCH + 1, BATCH)]


def spun(samples: list, box, points, with_scene: bool) -> float:
    """CPU [s] of publishing the samples in batches through the EventsExecutor, with or without the scene node."""
    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        feeder, pubs = _feeder(context)
        executor = EventsExecutor(context=context)
        executor.add_node(feeder)
        scenes = []
        if with_scene:
            node = SceneNode(context=context)
            executor.add_node(node)
            publish = node.pub.publish
            node.pub.publish = lambda msg: (scenes.append(1), publish(msg))
        pubs[contract.HULL_BOX].publish(box)
        pubs[contract.HULL_POINTS].publish(points)
        start = time.process_time()
        for i, batch in enumerate(batches(samples), 1):  # each ends on a due sample
            for sample in batch:
                for topic, raw in sample:
                    pubs[topic].publish(raw)
            while with_scene and len(scenes) < i:  # its scene out: the batch is consumed
                executor.spin_once(timeout_sec=1.0)
            executor.spin_once(timeout_sec=0.0)
        cpu_s = time.process_time() - start
        executor.shutdown()
        if with_scene:
            node.destroy_node()
        feeder.destroy_node()
    finally:
        rclpy.try_shutdown(context=context)
    return cpu_s


def main(n_samples: int = 3001) -> dict:
    """Measure the scene over ``n_samples`` samples (30 s of a 100 Hz run by default)."""
    samples, box, points = inputs(n_samples)
    results = direct(samples, box, points)
    with_scene = spun(samples, box, points, True)
    without = spun(samples, box, points, False)
    results["spun_us_per_sample"] = 1e6 * (with_scene - without) / sum(len(b) for b in batches(samples))
    results["budget_share_percent"] = 100.0 * results["us_per_sample"] / BUDGET_US
    print(f"bench scene_cpu_per_sample: {results['us_per_sample']:.3g} us")
    print(f"bench scene_cpu_per_marker_message: {results['us_per_marker_message']:.3g} us")
    print(f"bench scene_budget_share: {results['budget_share_percent']:.3g} %")
    print(f"bench scene_spun_cpu_per_sample: {results['spun_us_per_sample']:.3g} us")
    print(f"  a sample that is not due: {results['us_per_not_due_sample']:.3g} us (its pose's stamp read, its "
          "elevation counted)")
    print(f"  {results['samples']} samples, {results['due']} scenes; spun: with the scene {with_scene:.3f} s CPU, "
          f"the publishing alone {without:.3f} s")
    return results


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3001)
