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
