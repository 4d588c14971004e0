"""The graph's parameter files are checked name by name: rcl would silently ignore a typo."""

import re
from pathlib import Path

import pytest

from shipvib_control.graph.configuration import check_param_files
from shipvib_control.graph.offline import GraphConfig, main

PARAMS = Path(__file__).resolve().parents[3] / "ros2_ws" / "params"


def test_the_shipped_parameter_files_pass():
    for case in sorted(PARAMS.glob("case*.yaml")):
        check_param_files([PARAMS / "graph.yaml", case])


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("wave_generator:\n  ros__parameters:\n    hs: 3.0\n",
         "wave_generator: unknown parameter 'hs'; did you mean 'hs_m'?"),
        ("hexapod_plant:\n  ros__parameters:\n    ramp_s: 5.0\n", "unknown parameter 'ramp_s'"),
        ("/**:\n  ros__parameters:\n    dureation_s: 5.0\n", "/**: unknown parameter 'dureation_s'; did you mean"),
        ("wave_generater:\n  ros__parameters:\n    seed: 2\n", "unknown node section 'wave_generater'"),
        ("/**:\n  ros__parameters:\n    1: 2\n", "/**: unknown parameter '1'"),
    ],
)
def test_a_misspelt_name_or_section_is_refused_naming_file_and_name(tmp_path, text, message):
    path = tmp_path / "typo.yaml"
    path.write_text(text)
    with pytest.raises(ValueError, match="typo.yaml") as err:
        GraphConfig.from_param_files([PARAMS / "graph.yaml", path])
    assert message in str(err.value)


def test_a_wildcard_name_known_to_one_node_is_accepted(tmp_path):
    path = tmp_path / "shared.yaml"
    path.write_text("/**:\n  ros__parameters:\n    sample_rate_hz: 50.0\n    use_sim_time: true\n"
                    "    start_type_description_service: false\n")
    assert GraphConfig.from_param_files([PARAMS / "graph.yaml", path]).run.sample_rate_hz == 50.0


def test_check_option_validates_names_and_values_without_running(tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text("signal_conditioner:\n  ros__parameters:\n    z_scale: 2.0\n")
    assert main([str(PARAMS / "graph.yaml"), "--check"]) == 0
    assert main([str(PARAMS / "graph.yaml"), str(path), "--check"]) == 2
    assert "z_scale must be in [0, 1]" in capsys.readouterr().err


def test_every_node_s_values_are_checked_the_recorder_s_included(tmp_path):
    path = tmp_path / "recorder.yaml"
    path.write_text("recorder:\n  ros__parameters:\n    idle_timeout_s: 0.0\n")
    with pytest.raises(ValueError, match=re.escape("recorder: idle_timeout_s must be in (0, 3600] s")):
        check_param_files([PARAMS / "graph.yaml", path])


@pytest.mark.parametrize(("section", "name", "value"), [("hexapod_plant", "max_velocity_m_s", 0.5),
                                                        ("signal_conditioner", "duration_s", 60.0),
                                                        ("wave_generator", "mode", "realtime")])
def test_a_run_wide_parameter_set_for_one_node_only_is_refused(tmp_path, section, name, value):
    # the plant's limits are the conditioner's envelope; the run's end and pacing are every node's
    path = tmp_path / "one.yaml"
    path.write_text(f"{section}:\n  ros__parameters:\n    {name}: {value}\n")
    with pytest.raises(ValueError, match=rf"{name} must be the same for every node that declares it \(set it in "
                                         rf"/\*\*\), got .*{section} "):
        check_param_files([PARAMS / "graph.yaml", path])
    path.write_text(f"/**:\n  ros__parameters:\n    {name}: {value}\n")
    values = {node: getattr(c, name) for node, configs in check_param_files([PARAMS / "graph.yaml", path]).items()
              for c in configs if hasattr(c, name)}
    assert len(values) >= 2 and set(values.values()) == {value}  # every node that declares it runs with it
