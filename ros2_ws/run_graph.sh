#!/usr/bin/env bash
# Run the shipvib graph: every node of the graph manifest in its own process, the way a ROS 2
# user would start them by hand, then the recorder's bag. It prints the per-node command lines
# first; for seed Case 1 they read (paths shortened; `shipvib-run --print-commands` prints them):
#
#   ros2 run shipvib_control recorder --ros-args --params-file params/graph.yaml \
#       --params-file params/case1.yaml --params-file log/<run-id>/overrides.yaml
#   ros2 run shipvib_platform hexapod_plant --ros-args <the same files>
#   ros2 run shipvib_control signal_conditioner --ros-args <the same files>
#   ros2 run shipvib_ship ship_motion --ros-args <the same files>
#   ros2 run shipvib_waves wave_generator --ros-args <the same files>
#
# (without a ROS 2 install, `ros2 run PKG EXE` is the file it would start:
# ros2_ws/install/PKG/lib/PKG/EXE). Options, `--help` for all of them:
#
#   ros2_ws/run_graph.sh [--case 1|2] [--level 0-9] [--hs M] [--tp S] [--heading DEG]
#                        [--spectrum NAME] [--spreading NAME] [--duration S] [--seed N]
#                        [--mode lockstep|realtime] [--params FILE]... [--bag DIR] [--report]
#
# The launcher, shipvib-run, checks every parameter before any node starts, supervises the
# nodes and stops them all on Ctrl-C with the bag closed (docs/time.md). Build first: make build.
set -euo pipefail
ws=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
launcher="$ws/install/shipvib_control/lib/shipvib_control/shipvib-run"
[ -x "$launcher" ] || { echo "run_graph.sh: no colcon install in $ws/install: run 'make build' first" >&2; exit 2; }
set +u
# shellcheck disable=SC1091
. "$ws/install/setup.sh"
set -u
exec "$launcher" --workspace "$ws" "$@"
