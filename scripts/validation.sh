#!/usr/bin/env bash
# Regenerate docs/validation.md (and the figures in docs/validation/) from
# runs: the reference case, the rigid wall, the velocity and size series and
# the parametric study, each with the command that made it.
#
#   scripts/validation.sh                 # about 10-20 min on 2 cores
#   JOBS=2 scripts/validation.sh          # sweep/study points 2 at a time
#   SERIES_SPACING=0.002 scripts/validation.sh   # series + study at the default resolution (slower)
#   STEPS="study" scripts/validation.sh          # redo some steps, keep the other runs in OUT
#   NO_BUILD=1 scripts/validation.sh             # use the binaries in $CARGO_TARGET_DIR as they are
#
# Discretisation: a spacing sweep of the rigid-wall case (2.78, 1.85,
# 1.39 mm to SERIES_END, about 4 min) and a lattice-orientation sweep of the
# reference case.
#
# Resolution: the reference case and the rigid wall at the default
# resolution of their scenario files (spacing 2.78 mm, 3,112 particles,
# 0.8 ms); the series and the study at SERIES_SPACING (default 2.78 mm, 3,112
# particles) to SERIES_END (default 0.4 ms: the peak and the early
# post-peak phase; impulses of those runs are partial). Runs go to
# OUT (default out/validation); the page is written by
# scripts/validation_page.py.
set -uo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
OUT=${OUT:-out/validation}
JOBS=${JOBS:-1}
STEPS=${STEPS:-reference rigid-wall velocity size spacing lattice study}
SERIES_SPACING=${SERIES_SPACING:-0.00278}
SERIES_END=${SERIES_END:-4e-4}
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$ROOT/target}

if [ -z "${NO_BUILD:-}" ]; then
    cargo build --release --workspace || exit 2
fi
HAIL="$CARGO_TARGET_DIR/release/hail"
mkdir -p "$OUT"

# step NAME hail ARGS...: run, record the command (as `hail ...`) and its exit code.
step() {
    local name=$1
    shift
    shift # the word "hail"
    case " $STEPS " in
    *" $name "*) ;;
    *)
        echo "== $name: skipped (not in STEPS; keeping $OUT/$name)"
        return 0
        ;;
    esac
    rm -f "$OUT/$name.cmd" "$OUT/$name.rc"
    # A sweep/study folder keeps its plan and completed cases (they are not
    # run again, and another plan there is refused): a step redone starts clean.
    rm -rf "${OUT:?}/$name"
    echo "hail $*" >"$OUT/$name.cmd"
    echo "== $name: hail $*"
    local t0=$SECONDS
    "$HAIL" "$@"
    local rc=$?
    echo "$rc $((SECONDS - t0))" >"$OUT/$name.rc"
    echo "== $name: exit $rc after $((SECONDS - t0)) s"
}

step reference hail run models/scenarios/reference.toml --out "$OUT/reference" --quiet --set output.vtk_interval_s=1e-4
[ -f "$OUT/reference/summary.json" ] && "$HAIL" report "$OUT/reference" --html
step rigid-wall hail run models/scenarios/rigid-wall.toml --out "$OUT/rigid-wall" --quiet
[ -f "$OUT/rigid-wall/summary.json" ] && "$HAIL" report "$OUT/rigid-wall"
step velocity hail sweep models/scenarios/reference.toml --vary projectile.velocity_mps=40,70,100,150 \
    --set projectile.spacing_m="$SERIES_SPACING" --set run.end_time_s="$SERIES_END" --jobs "$JOBS" --out "$OUT/velocity"
step size hail sweep models/scenarios/reference.toml --vary projectile.diameter_m=0.04,0.05,0.06 \
    --set projectile.spacing_m="$SERIES_SPACING" --set run.end_time_s="$SERIES_END" --jobs "$JOBS" --out "$OUT/size"
step spacing hail sweep models/scenarios/rigid-wall.toml --vary projectile.spacing_m=0.00278,0.001853,0.00139 \
    --set run.end_time_s="$SERIES_END" --jobs "$JOBS" --out "$OUT/spacing"
step lattice hail sweep models/scenarios/reference.toml --vary projectile.lattice=oblique,diagonal,axes \
    --set run.end_time_s="$SERIES_END" --jobs "$JOBS" --out "$OUT/lattice"
step study hail study models/scenarios/parametric-study.toml \
    --set projectile.spacing_m="$SERIES_SPACING" --set run.end_time_s="$SERIES_END" --jobs "$JOBS" --out "$OUT/study"

python3 scripts/validation_page.py "$OUT" docs/validation.md
