"""Each node publishes and subscribes exactly the topics the manifest says (the recorder records from them)."""

import pytest

from shipvib_common.manifest import GRAPH


@pytest.mark.parametrize("spec", GRAPH, ids=lambda s: s.name)
def test_a_node_s_topics_are_the_manifest_s(context, spec, tmp_path):
    overrides = []
    if spec.name == "recorder":
        from rclpy.parameter import Parameter

        overrides = [Parameter("bag_path", value=str(tmp_path / "bag"))]
    node = spec.load_node_class()(context=context, parameter_overrides=overrides)
    try:
        published = {p.topic_name for p in node.publishers} - {"/rosout", "/parameter_events"}
        subscribed = {s.topic_name for s in node.subscriptions} - {"/parameter_events"}
        assert published == set(spec.outputs)
        assert subscribed == set(spec.inputs)
    finally:
        node.destroy_node()


def test_the_player_s_topics_are_the_manifest_s_and_it_never_plays_what_paces_it(context, tmp_path):
    from pose_bag import write_pose_bag
    from rclpy.parameter import Parameter

    from shipvib_common import contract
    from shipvib_common.errors import ConfigError
    from shipvib_common.manifest import PLAYER

    bag = write_pose_bag(tmp_path / "bag", 5)
    node = PLAYER.load_node_class()(context=context, parameter_overrides=[
        Parameter("source_bag", value=str(bag)), Parameter("lockstep", value=True)])
    try:
        published = {p.topic_name for p in node.publishers} - {"/rosout", "/parameter_events"}
        subscribed = {s.topic_name for s in node.subscriptions} - {"/parameter_events"}
        assert published == set(PLAYER.outputs) and subscribed == set(PLAYER.inputs)
    finally:
        node.destroy_node()
    with pytest.raises(ConfigError, match="cannot also play /platform/pose"):
        PLAYER.load_node_class()(context=context, parameter_overrides=[
            Parameter("source_bag", value=str(bag)), Parameter("lockstep", value=True),
            Parameter("remap", value=[f"{contract.SHIP_POSE}:=/x", f"{contract.CLOCK}:={contract.PLATFORM_POSE}"])])
