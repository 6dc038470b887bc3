#!/usr/bin/env bash
# Ours against Pinocchio on the same models, in one run (docs/performance.md, "Trees against
# Pinocchio"). Not part of CI.
#
#   bash scripts/bench_vs_pinocchio.sh [--seconds S]
#
# 1. Installs `pin` (Pinocchio 4.x) and `cmeel-eigen` (the Eigen headers the wheel's headers need)
#    into target/pin-venv, and compiles scripts/pinocchio_bench.cpp against the wheel's headers
#    with -O3 -march=native (about 5 CPU minutes; redone only when the source changes).
# 2. Runs `cargo bench --bench trees`, which also writes its random serial chains as URDF.
# 3. Writes each model as Pinocchio sees it (scripts/pinocchio_model.py: the wheel's URDF parser,
#    fixed base, gravity (0, 0, -9.80665)) and times crba, nonLinearEffects and aba on it.
# 4. Prints ours (criterion's median), Pinocchio's (median over batches; for crba and aba the
#    faster of its LOCAL and WORLD conventions) and the ratio ours / Pinocchio.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER=1.0
MEASURE=3
while [ $# -gt 0 ]; do
    case "$1" in
        --seconds) SECONDS_PER=$2; MEASURE=$2; shift 2 ;;
        *) echo "unknown argument $1" >&2; exit 2 ;;
    esac
done
VENV=${PIN_VENV:-target/pin-venv}
OUT=target/pin-bench
mkdir -p "$OUT/urdf"
if [ ! -x "$VENV/bin/python" ]; then
    "${PYTHON:-python3}" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check "pin>=4,<5" cmeel-eigen numpy
PREFIX=$("$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')/cmeel.prefix
[ -d "$PREFIX/include/pinocchio" ] || { echo "no Pinocchio headers under $PREFIX" >&2; exit 1; }
[ -d "$PREFIX/include/eigen3" ] || { echo "no Eigen headers under $PREFIX (cmeel-eigen)" >&2; exit 1; }

BIN=$OUT/pinocchio_bench
if [ ! -x "$BIN" ] || [ scripts/pinocchio_bench.cpp -nt "$BIN" ]; then
    echo "== compiling the Pinocchio anchor (-O3 -march=native)"
    # The definitions are those of the wheel's CMake targets, except
    # PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION: without it the algorithms are instantiated here,
    # for this machine, instead of linked from the wheel's baseline-x86-64 libraries.
    g++ -std=c++17 -O3 -march=native -DNDEBUG \
        -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
        -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 \
        -I"$PREFIX/include" -I"$PREFIX/include/eigen3" \
        scripts/pinocchio_bench.cpp -o "$BIN" \
        -L"$PREFIX/lib" -Wl,-rpath,"$PREFIX/lib" -lboost_serialization
fi

echo "== ours: cargo bench --bench trees (load average: $(cut -d' ' -f1-3 /proc/loadavg))"
TREES_BENCH_URDF_DIR=$PWD/$OUT/urdf cargo bench --bench trees -- \
    --warm-up-time 1 --measurement-time "$MEASURE" >"$OUT/criterion.log" 2>&1 ||
    { tail -30 "$OUT/criterion.log" >&2; exit 1; }

echo "== Pinocchio $("$VENV/bin/python" -c 'import pinocchio; print(pinocchio.__version__)') (load average: $(cut -d' ' -f1-3 /proc/loadavg))"
declare -A URDF=(
    [ur5]=tests/data/ur5/ur5_robot.urdf
    [panda]=tests/data/panda/panda.urdf
    [centauro]=benches/data/centauro.urdf
    [serial6]=$OUT/urdf/serial6.urdf
    [serial12]=$OUT/urdf/serial12.urdf
    [serial24]=$OUT/urdf/serial24.urdf
    [serial48]=$OUT/urdf/serial48.urdf
)
MODELS="ur5 panda centauro serial6 serial12 serial24 serial48"
for m in $MODELS; do
    "$VENV/bin/python" scripts/pinocchio_model.py "${URDF[$m]}" "$OUT/$m.txt" >/dev/null
    "$BIN" "$OUT/$m.txt" --seconds "$SECONDS_PER" >"$OUT/$m.json"
done

"$VENV/bin/python" - "$OUT" $MODELS <<'PY'
import json, sys
from pathlib import Path
out, models = Path(sys.argv[1]), sys.argv[2:]
crit = Path("target/criterion")
def ours(group, m):
    return json.loads((crit / group / m / "new" / "estimates.json").read_text())["median"]["point_estimate"]
rows = []
print(f"{'model':10s} {'dof':>4s} | {'A(q)':>8s} {'crba':>8s} {'ratio':>6s} | {'c+g':>8s} {'nle':>8s} {'ratio':>6s} | {'fd':>8s} {'aba':>8s} {'ratio':>6s}")
print("-" * 96)
worst = 0.0
for m in models:
    p = json.loads((out / f"{m}.json").read_text())
    a, h, f = ours("trees_mass_matrix", m), ours("trees_nonlinear_effects", m), ours("trees_forward_dynamics", m)
    pc, pn, pa = min(p["crba_local"], p["crba_world"]), p["nle"], min(p["aba_local"], p["aba_world"])
    r = (a / pc, h / pn, f / pa)
    worst = max(worst, *r)
    print(f"{m:10s} {p['nv']:4d} | {a:8.0f} {pc:8.0f} {r[0]:6.2f} | {h:8.0f} {pn:8.0f} {r[1]:6.2f} | {f:8.0f} {pa:8.0f} {r[2]:6.2f}")
print("ns per call; ours: criterion median; Pinocchio: median over batches, crba and aba the faster of LOCAL/WORLD")
print(f"largest ratio ours / Pinocchio: {worst:.2f} (target <= 0.5)")
PY
