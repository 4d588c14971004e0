"""The bem and rao ship models in the graph: the same samples as the offline runner, the sea from its table."""

import numpy as np
import pytest
from harness import PARAMS, raw_messages, run_graph_in_process, write_overrides
from rclpy.serialization import deserialize_message
from std_msgs.msg import Float64MultiArray

from shipvib_common import contract
from shipvib_common.multiarray import table_of
from shipvib_control.bag.reader import read_run
from shipvib_control.graph.offline import GraphConfig, run_offline
from shipvib_waves.synthesis import build_wave_field

pytestmark = pytest.mark.integration

DURATION_S = 3.0
N = int(DURATION_S * 100) + 1


@pytest.mark.parametrize("model", ["bem", "rao"])
def test_graph_equals_offline_and_records_the_sea_it_used(model, tmp_path):
    files = [PARAMS / "graph.yaml", PARAMS / "case2.yaml",
             write_overrides(tmp_path / "o.yaml", duration_s=DURATION_S, ramp_s=1.0, seed=5, model=model)]
    bag = tmp_path / "bag"
    state = run_graph_in_process(files, bag)
    assert state["done"] and state["published"] == N
    graph = read_run(bag)
    config = GraphConfig.from_param_files(files)
    offline = run_offline(config)
    for name, expected in offline.signals().items():
        np.testing.assert_array_equal(getattr(graph, name), expected, err_msg=name)
    assert np.ptp(graph.ship_rpy_rad[:, 0]) > 1e-3  # case 2 is a beam sea: the ship rolls
    ((t_ns, data),) = raw_messages(bag, [contract.WAVE_COMPONENTS])[contract.WAVE_COMPONENTS]
    table = table_of(deserialize_message(data, Float64MultiArray), contract.WAVE_COMPONENT_FIELDS)
    assert t_ns == 0
    np.testing.assert_array_equal(table, build_wave_field(config.sea).table())
