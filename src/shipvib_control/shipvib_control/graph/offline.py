"""The offline runner: the four cores chained in one process, no ROS graph.

It computes, sample by sample, exactly what the graph computes (same cores, same
per-sample drivers, the same quaternion round trip the messages impose), so it is the
test oracle for the graph and the baseline of the benchmarks. CLI ``shipvib-offline``
reads the graph's own parameter files.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
import typing
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from shipvib_common.contract import AXES, CONDITIONING_FIELDS, LEG_STATE_FIELDS
from shipvib_common.errors import ConfigError, DivergedError
from shipvib_common.rotation import wire_rpy
from shipvib_control.bag.record import RunRecord
from shipvib_control.conditioning import Conditioner, ConditionerConfig
from shipvib_control.graph.configuration import check_param_files, config_of
from shipvib_platform.actuator import ActuatorLimits, DriveModel
from shipvib_platform.controller import ControllerSettings
from shipvib_platform.envelope import EnvelopeConfig
from shipvib_platform.geometry import emotion_1500
from shipvib_platform.pid import PidGains
from shipvib_platform.sampling import PlantSettings, build_plant
from shipvib_ship.config import ShipConfig
from shipvib_ship.excitation import SeaComponents
from shipvib_ship.models import build_ship_model, hull_points
from shipvib_ship.sampling import PointMotion, SampledShip
from shipvib_waves.config import SeaConfig
from shipvib_waves.synthesis import build_wave_field
from shipvib_waves.timing import RunConfig


@dataclasses.dataclass(frozen=True)
class GraphConfig:
    """Every configuration of a run, as the four nodes get them."""

    sea: SeaConfig = dataclasses.field(default_factory=SeaConfig)
    run: RunConfig = dataclasses.field(default_factory=RunConfig)
    ship: ShipConfig = dataclasses.field(default_factory=ShipConfig)
    conditioner: ConditionerConfig = dataclasses.field(default_factory=ConditionerConfig)
    gains: PidGains = dataclasses.field(default_factory=PidGains)
    plant: PlantSettings = dataclasses.field(default_factory=PlantSettings)
    control: ControllerSettings = dataclasses.field(default_factory=ControllerSettings)
    limits: ActuatorLimits = dataclasses.field(default_factory=ActuatorLimits)
    drive: DriveModel = dataclasses.field(default_factory=DriveModel)
    envelope: EnvelopeConfig = dataclasses.field(default_factory=EnvelopeConfig)

    @classmethod
    def from_param_files(cls, files: Iterable[Path | str]) -> GraphConfig:
        """Read the configurations from ROS 2 parameter files (as ``--params-file`` would).

        Unlike rcl, which ignores a name that no node declares, a misspelt name or node
        section is refused (see ``configuration.check_param_files``).
        """
        return cls.from_node_configs(check_param_files(files))

    @classmethod
    def from_node_configs(cls, configs: dict[str, tuple]) -> GraphConfig:
        """Pick the cores' configurations out of every node's (``configuration.check_param_files``)."""
        return cls(**{name: config_of(configs, kind) for name, kind in typing.get_type_hints(cls).items()})

    def with_duration(self, duration_s: float) -> GraphConfig:
        """The same run, ``duration_s`` long (the wave generator ends it there, the conditioner parks there)."""
        return dataclasses.replace(self, run=dataclasses.replace(self.run, duration_s=duration_s),
                                   conditioner=dataclasses.replace(self.conditioner, duration_s=duration_s),
                                   plant=dataclasses.replace(self.plant, duration_s=duration_s))


def run_offline(config: GraphConfig) -> RunRecord:
    """All samples of a run, computed in one process."""
    run = config.run
    field = build_wave_field(config.sea)
    ship = SampledShip(build_ship_model(config.ship, SeaComponents.from_rows(field.table())))
    x_m, y_m, _ = hull_points(config.ship)
    waves = field.point_evaluator(x_m, y_m)
    conditioner = Conditioner(config.conditioner, emotion_1500().geometry, config.limits, config.envelope)
    plant = build_plant(config.gains, config.plant, config.limits, config.drive, config.control)
    n = run.n_samples
    rec = RunRecord(
        t_ns=np.arange(n, dtype=np.int64) * run.sample_period_ns,
        waves=np.empty((n, 4, x_m.size)),
        ship_position_m=np.empty((n, 3)),
        ship_rpy_rad=np.empty((n, 3)),
        reference_position_m=np.empty((n, 3)),
        reference_rpy_rad=np.empty((n, 3)),
        setpoints_m=np.empty((n, 6)),
        platform_position_m=np.empty((n, 3)),
        platform_rpy_rad=np.empty((n, 3)),
        leg_state=np.empty((n, len(LEG_STATE_FIELDS), 6)),
        conditioning=np.empty((n, len(CONDITIONING_FIELDS), len(AXES))),
        **{f"point_{name}": np.empty((n, 3)) for name in PointMotion._fields},
        sea=config.sea.describe(),
        point_m=config.conditioner.point_m,
    )
    for k in range(n):
        t_ns = int(rec.t_ns[k])
        rec.waves[k] = waves.evaluate(t_ns * 1e-9)
        position, rpy = ship.sample(t_ns, rec.waves[k])
        rec.ship_position_m[k], rec.ship_rpy_rad[k] = position, wire_rpy(rpy)
        for name, value in zip(PointMotion._fields, ship.point_motion(), strict=True):  # /ship/point/*: float64
            getattr(rec, f"point_{name}")[k] = value  # fields, exact on the wire (orientation: the ship's)
        ref = conditioner.step(t_ns, position, rec.ship_rpy_rad[k])
        rec.reference_position_m[k], rec.reference_rpy_rad[k] = ref.position_m, wire_rpy(ref.rpy_rad)
        rec.setpoints_m[k], rec.conditioning[k] = ref.legs_m, ref.account
        plant.sample(t_ns, ref.legs_m, ref.position_m, rec.reference_rpy_rad[k])
        rec.platform_position_m[k] = plant.plant.position_m
        rec.platform_rpy_rad[k] = wire_rpy(plant.plant.rpy_rad)
        rec.leg_state[k] = plant.plant.leg_state
    return rec


def main(argv: list[str] | None = None) -> int:
    """``shipvib-offline PARAMS.yaml... [--duration S] [--settle S] [--check]``: run offline, print the summary."""
    from shipvib_control.bag.report import format_summary, seconds_arg, settling_with_warning, tracking_stats
    from shipvib_control.bag.run_info import RunInfo
    from shipvib_control.graph.configuration import resolved_sections

    parser = argparse.ArgumentParser(prog="shipvib-offline", description=__doc__.splitlines()[0])
    parser.add_argument("params", nargs="+", type=Path, help="ROS 2 parameter files, later ones win")
    parser.add_argument("--duration", type=float, help="override duration_s [s]")
    parser.add_argument("--settle", type=seconds_arg, default=30.0,
                        help="settling time excluded from the statistics [s]; at most half the run")
    parser.add_argument("--check", action="store_true",
                        help="only check the files: every name known to the graph, every value valid")
    args = parser.parse_args(argv)
    try:
        node_configs = check_param_files(args.params)
        config = GraphConfig.from_node_configs(node_configs)
        if args.check:
            return 0
        if args.duration is not None:
            config = config.with_duration(args.duration)
        start = time.perf_counter()
        record = run_offline(config)
        wall_s = time.perf_counter() - start
        x_m, y_m, _ = hull_points(config.ship)
        info = RunInfo.from_sections(resolved_sections(node_configs), name="offline", sea=record.sea,
                                     hull_points_m=np.vstack([x_m, y_m]))
        stats = tracking_stats(record, settling_with_warning(float(record.t_s[-1]), args.settle, parser.prog), info)
    except (OSError, ConfigError) as err:
        print(f"shipvib-offline: {err}", file=sys.stderr)
        return 2
    except DivergedError as err:
        print(f"shipvib-offline: {err}", file=sys.stderr)
        return 1
    print(format_summary(stats))
    print(f"offline: {record.t_s[-1]:g} s simulated in {wall_s:.2f} s wall ({record.t_s[-1] / wall_s:.1f}x real time)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
