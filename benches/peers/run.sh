#!/usr/bin/env bash
# Builds the OMPL + FCL peer and runs it beside `asmc bench-motion` on MotionBenchMaker's
# problems, one robot after the other on the same machine, then prints the ratios of the
# median planning times and of the state checks per second.
#
#   bash benches/peers/run.sh [MBM_DIR] [TIMEOUT_MS]
#
# Needs the Debian packages libompl-dev, libfcl-dev, liburdfdom-dev and libeigen3-dev
# (installed when missing, as root).
set -euo pipefail
cd "$(dirname "$0")/../.."
mbm=${1:-../shared/data/mbm}
timeout=${2:-1000}
if [ ! -d /usr/include/ompl-1.5 ] && [ -z "$(ls -d /usr/include/ompl-* 2>/dev/null)" ]; then
    apt-get update && DEBIAN_FRONTEND=noninteractive apt-get install -y libompl-dev libfcl-dev liburdfdom-dev libeigen3-dev
fi
ompl_include=$(ls -d /usr/include/ompl-* | head -1)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
g++ -O2 -std=c++17 benches/peers/ompl_fcl.cpp -o "$work/ompl_fcl" -I"$ompl_include" -I/usr/include/eigen3 -lompl -lfcl -lccd
cargo build --release --quiet
asmc=target/release/asmc
for robot in ur5 panda; do
    args=("$mbm/$robot/${robot}_spherized.urdf" "$mbm/$robot/problems.tar.bz2" --srdf "$mbm/$robot/$robot.srdf")
    "$asmc" bench-motion "${args[@]}" --export-peer "$work/$robot.txt"
    echo "== $robot: OMPL RRTConnect + FCL"
    "$work/ompl_fcl" "$work/$robot.txt" "$timeout" | tee "$work/$robot.ompl"
    echo "== $robot: asmc"
    "$asmc" bench-motion "${args[@]}" --timeout-ms "$timeout" | tee "$work/$robot.asmc"
    python3 - "$work/$robot.ompl" "$work/$robot.asmc" "$robot" <<'PY'
import sys
def row(path):
    for line in open(path):
        if line.startswith("all "):
            f = line.split()
            return float(f[3]), float(f[6])
ompl, asmc = row(sys.argv[1]), row(sys.argv[2])
print(f"== {sys.argv[3]}: median OMPL/asmc = {ompl[0] / asmc[0]:.1f}x, checks per second asmc/OMPL = {asmc[1] / ompl[1]:.1f}x")
PY
done
