#!/usr/bin/env bash
# Builds solvers/cfdemSolverVOF into BUILD_DIR/bin with wmake over Debian's OpenFOAM.
# Idempotent: does nothing when the binary is newer than every solver source.
# Usage: scripts/build_solver.sh BUILD_DIR
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(mkdir -p "${1:-build}" && cd "${1:-build}" && pwd)
src="$root/solvers/cfdemSolverVOF"
bin="$build/bin/cfdemSolverVOF"

if [ ! -f "$build/openfoam-src/.ready" ]; then
    echo "build_solver: OpenFOAM sources missing in $build; run scripts/setup_system.sh $build first" >&2
    exit 2
fi
# Linked against the LIGGGHTS that runs the DEM (scripts/build_liggghts.sh chose it), found by
# rpath: the solver and the stand-alone stages then step the same engine.
field() { sed -n "s/.*\"$1\": \"\([^\"]*\)\".*/\1/p" "$build/liggghts.json" 2>/dev/null | head -1 || true; }
inc="$(field include_dir)"
lib_dir="$(field library_dir)"
export LIGGGHTS_INC="${inc:-/usr/include/liggghts}"
export LIGGGHTS_LIBS="${lib_dir:+-L$lib_dir -Wl,-rpath,$lib_dir }-lliggghts"
engine_stamp="$build/bin/.cfdemSolverVOF.liggghts"
if [ -x "$bin" ] && [ "$(cat "$engine_stamp" 2>/dev/null)" = "$LIGGGHTS_INC $LIGGGHTS_LIBS" ] \
   && [ -z "$(find "$src" -type f -newer "$bin" -not -path '*/Make/linux64*' -print -quit)" ]; then
    echo "build_solver: $bin is up to date"
    exit 0
fi

# shellcheck disable=SC1091
source "$root/scripts/foam_env.sh" "$build"
set -e
echo "build_solver: compiling cfdemSolverVOF against $LIGGGHTS_INC (log: $build/cfdemSolverVOF.build.log)"
if [ "$(cat "$engine_stamp" 2>/dev/null)" != "$LIGGGHTS_INC $LIGGGHTS_LIBS" ]; then
    (cd "$src" && wclean) >/dev/null 2>&1 || true   # objects compiled against the other engine's headers
fi
if ! (cd "$src" && wmake) >"$build/cfdemSolverVOF.build.log" 2>&1; then
    grep -m 20 -E ": error|Error [0-9]" "$build/cfdemSolverVOF.build.log" >&2 || tail -20 "$build/cfdemSolverVOF.build.log" >&2
    echo "build_solver: build failed; full log: $build/cfdemSolverVOF.build.log" >&2
    exit 1
fi
test -x "$bin"
touch "$bin"
echo "$LIGGGHTS_INC $LIGGGHTS_LIBS" >"$engine_stamp"
echo "build_solver: built $bin"
