#!/usr/bin/env bash
# LIGGGHTS built for this CPU, kept only where it is faster than Debian's on our beads.
#
# 1. Builds LIGGGHTS 3.8.0 from Debian's source package (the upstream tarball Debian ships,
#    checked against the .dsc's sha256) with FLAGS below, into a cache outside the work tree
#    keyed by the tarball, our patch, the flags, the compiler and the CPU: a second set-up, or
#    a second checkout, on the same machine finds it there and builds nothing.
# 2. Times both engines on scripts/liggghts/speedcheck.in (the default collapse's beads in a
#    settled bed, one core), in alternation, and writes the choice to BUILD/liggghts.json, which
#    cfdemrun (engines/liggghts.py), `cfdemrun doctor` and scripts/build_solver.sh read.
# Debian's engine stays the fallback: when the build fails and when the built one is not faster.
# It is also the default: on the reference machine (2 cores of an AMD EPYC) the build was not
# measurably faster (docs/design.md), so `make setup` only writes Debian's choice, keeping a
# build chosen before; `make engine` (CFDEMRUN_NATIVE_LIGGGHTS=1) builds and times it here.
# Usage: [CFDEMRUN_NATIVE_LIGGGHTS=1] scripts/build_liggghts.sh BUILD_DIR
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(mkdir -p "${1:-build}" && cd "${1:-build}" && pwd)
choice="$build/liggghts.json"
patch_file="$root/scripts/liggghts/gcc12.patch"
check_in="$root/scripts/liggghts/speedcheck.in"
# -O3 and this CPU's instruction set; the rest is what upstream's CMakeLists sets (-w: its
# thousands of warnings bury a real error in the log).
FLAGS="-O3 -march=native -funroll-loops -fstrict-aliasing -std=c++11 -fPIC -w"
KEEP_RATIO=1.03     # the built engine is kept when it is at least 3 % faster, in every pair
PAIRS=3

debian_choice() {  # why
    printf '{"engine": "debian", "binary": "/usr/bin/liggghts", "include_dir": "/usr/include/liggghts",\n "library_dir": "", "why": "%s"}\n' "$1" >"$choice"
    echo "build_liggghts: using Debian's LIGGGHTS: $1"
}

if [ "${CFDEMRUN_NATIVE_LIGGGHTS:-0}" != 1 ]; then
    kept=$(sed -n 's/.*"binary": "\([^"]*\)".*/\1/p' "$choice" 2>/dev/null | head -1 || true)
    if grep -q '"engine": "native"' "$choice" 2>/dev/null && [ -x "$kept" ]; then
        echo "build_liggghts: keeping the build for this CPU chosen by make engine ($kept)"
    else
        debian_choice "Debian's, the default: a build for the CPU was not measurably faster on the reference machine (make engine builds and times one here)"
    fi
    exit 0
fi

# The source: Debian's package of the installed version (apt-get source needs the deb-src
# entries that setup_system.sh adds). Where the mirror lacks the debian/ tarball, the upstream
# tarball alone is enough: Debian's patches are packaging and VTK fixes, none in the DEM.
dl=$(mktemp -d)
trap 'rm -rf "$dl"' EXIT
(cd "$dl" && apt-get source --download-only -q liggghts >/dev/null 2>&1) || true
dsc=$(ls "$dl"/liggghts_*.dsc 2>/dev/null | head -1)
orig=$(ls "$dl"/liggghts_*.orig.tar.* 2>/dev/null | head -1)
if [ -z "$dsc" ] || [ -z "$orig" ]; then
    debian_choice "apt-get source liggghts gave no upstream tarball (deb-src entries missing?)"
    exit 0
fi
want=$(awk '/^Checksums-Sha256:/{s=1; next} s && /orig\.tar/{print $1; exit}' "$dsc")
have=$(sha256sum "$orig" | cut -d' ' -f1)
if [ "$want" != "$have" ]; then
    debian_choice "the upstream tarball's sha256 $have is not the .dsc's $want"
    exit 0
fi

cpu=$(grep -m1 '^model name' /proc/cpuinfo | cut -d: -f2- | xargs || true)
key=$( { echo "$have"; cat "$patch_file"; echo "$FLAGS"; g++ --version | head -1;
         grep -m1 '^model name' /proc/cpuinfo; grep -m1 '^flags' /proc/cpuinfo; } | sha256sum | cut -c1-16)
cache="${CFDEMRUN_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/cfdemrun}/liggghts/3.8.0-$key"

if [ -f "$cache/.failed" ]; then
    debian_choice "the build for this CPU failed before (log: $cache/build.log; remove $cache to retry)"
    exit 0
fi
if [ ! -f "$cache/.ready" ]; then
    echo "build_liggghts: building LIGGGHTS 3.8.0 for this CPU ($cpu) into $cache (about 6 min on 2 cores)"
    rm -rf "$cache" && mkdir -p "$cache"
    started=$(date +%s)
    tar -xf "$orig" -C "$cache"
    tree=$(ls -d "$cache"/LIGGGHTS-*)
    src="$tree/src"
    patch -s -d "$tree" -p1 <"$patch_file"
    # VTK's mesh dump includes VTK's headers unguarded; cfdemrun writes no VTK from LIGGGHTS.
    rm -f "$src/dump_mesh_vtk.cpp" "$src/dump_mesh_vtk.h"
    mkdir -p "$cache/build"
    if ! (cd "$cache/build" \
          && cmake "$src" -DCMAKE_BUILD_TYPE=None -DCMAKE_CXX_FLAGS="$FLAGS" \
               -DCMAKE_DISABLE_FIND_PACKAGE_VTK=ON -DCMAKE_DISABLE_FIND_PACKAGE_JPEG=ON \
          && make -j"$(nproc)" liggghts_shared liggghts_bin) >"$cache/build.log" 2>&1; then
        grep -m 10 "error" "$cache/build.log" >&2 || tail -20 "$cache/build.log" >&2
        touch "$cache/.failed"
        debian_choice "the build failed (log: $cache/build.log)"
        exit 0
    fi
    mkdir -p "$cache/bin" "$cache/lib" "$cache/include"
    cp "$cache/build/liggghts" "$cache/bin/"
    cp "$cache/build/libliggghts.so" "$cache/lib/"
    cp "$src"/*.h "$cache/include/"
    rm -rf "$cache/build" "$tree"   # 300 MB of objects and sources
    echo "$(( $(date +%s) - started ))" >"$cache/build_seconds"
    touch "$cache/.ready"
    echo "build_liggghts: built in $(cat "$cache/build_seconds") s"
fi

# Keep the choice already made for this very build.
if [ -f "$choice" ] && grep -q "\"key\": \"$key\"" "$choice"; then
    echo "build_liggghts: $(sed -n 's/.*"why": "\(.*\)".*/\1/p' "$choice")"
    exit 0
fi

loop_seconds() {  # binary -> the measured stretch's loop time [s]
    local run
    run=$(mktemp -d)
    (cd "$run" && "$1" -in "$check_in" -log none -nocite) | awk '/^Loop time of/{t=$4} END{print t}'
    rm -rf "$run"
}
echo "build_liggghts: timing the built engine against Debian's on the default beads ($PAIRS pairs, about 2 min)"
ratios=()
native_s=()
debian_s=()
for _ in $(seq "$PAIRS"); do
    d=$(loop_seconds /usr/bin/liggghts)
    n=$(loop_seconds "$cache/bin/liggghts")
    debian_s+=("$d"); native_s+=("$n")
    ratios+=("$(awk -v d="$d" -v n="$n" 'BEGIN{printf "%.4f", d / n}')")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END{print a[int((NR + 1) / 2)]}'; }
ratio=$(median "${ratios[@]}")
worst=$(printf '%s\n' "${ratios[@]}" | sort -g | head -1)
steps=$(awk '/^run/{n=$2} END{print n}' "$check_in")
atoms=$(awk '/particles_in_region/{for(i=1;i<=NF;i++) if($i=="particles_in_region") print $(i+1)}' "$check_in")
rate() { awk -v s="$1" -v n="$steps" -v a="$atoms" 'BEGIN{printf "%.4g", n * a / s}'; }
native_rate=$(rate "$(median "${native_s[@]}")")
debian_rate=$(rate "$(median "${debian_s[@]}")")
if awk -v r="$ratio" -v w="$worst" -v k="$KEEP_RATIO" 'BEGIN{exit !(r >= k && w > 1)}'; then
    engine=native; binary="$cache/bin/liggghts"; inc="$cache/include"; lib="$cache/lib"
    why="the build for this CPU: ${ratio}x Debian's on the default beads (pairs ${ratios[*]})"
else
    engine=debian; binary=/usr/bin/liggghts; inc=/usr/include/liggghts; lib=""
    why="Debian's: the build for this CPU was only ${ratio}x as fast (pairs ${ratios[*]}; kept from ${KEEP_RATIO}x)"
fi
cat >"$choice" <<EOF
{"engine": "$engine", "binary": "$binary", "include_dir": "$inc", "library_dir": "$lib",
 "key": "$key", "cache": "$cache", "flags": "$FLAGS", "cpu": "$cpu",
 "build_seconds": $(cat "$cache/build_seconds" 2>/dev/null || echo null),
 "check_rate": {"native": $native_rate, "debian": $debian_rate, "unit": "particle-steps/s on 1 core"},
 "ratio": $ratio, "pairs": [$(IFS=,; echo "${ratios[*]}")],
 "why": "$why"}
EOF
echo "build_liggghts: $why"
