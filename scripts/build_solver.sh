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
if [ -x "$bin" ] && [ -z "$(find "$src" -type f -newer "$bin" -not -path '*/Make/linux64*' -print -quit)" ]; then
    echo "build_solver: $bin is up to date"
    exit 0
fi

# shellcheck disable=SC1091
source "$root/scripts/foam_env.sh" "$build"
set -e
echo "build_solver: compiling cfdemSolverVOF (log: $build/cfdemSolverVOF.build.log)"
if ! (cd "$src" && wmake) >"$build/cfdemSolverVOF.build.log" 2>&1; then
    grep -m 20 -E ": error|Error [0-9]" "$build/cfdemSolverVOF.build.log" >&2 || tail -20 "$build/cfdemSolverVOF.build.log" >&2
    echo "build_solver: build failed; full log: $build/cfdemSolverVOF.build.log" >&2
    exit 1
fi
test -x "$bin"
touch "$bin"
echo "build_solver: built $bin"
