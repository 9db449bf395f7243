#!/usr/bin/env bash
# Installs what cfdemrun needs from Debian and prepares OpenFOAM's headers and wmake.
# Idempotent: every step is skipped when its result is already there.
# Usage: scripts/setup_system.sh BUILD_DIR
set -euo pipefail
build=$(mkdir -p "${1:-build}" && cd "${1:-build}" && pwd)

SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive

packages="python3 python3-venv python3-pip make g++ dpkg-dev xz-utils
          openfoam libopenfoam liggghts libliggghts-dev openmpi-bin libopenmpi-dev flex bison
          cmake patch"
missing=""
for p in $packages; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
    echo "setup: installing Debian packages:$missing"
    $SUDO apt-get update -q
    $SUDO apt-get install -y -q --no-install-recommends $missing
fi

# OpenFOAM headers and wmake come from Debian's own source package of the same version.
foam_src="$build/openfoam-src"
if [ ! -f "$foam_src/.ready" ]; then
    src_list=/etc/apt/sources.list.d/cfdemrun-deb-src.sources
    if ! apt-get source --print-uris openfoam >/dev/null 2>&1; then
        echo "setup: adding deb-src entries derived from this machine's apt sources"
        if ls /etc/apt/sources.list.d/*.sources >/dev/null 2>&1; then
            cat /etc/apt/sources.list.d/debian.sources 2>/dev/null \
              || cat /etc/apt/sources.list.d/*.sources
        else
            grep -E '^deb ' /etc/apt/sources.list | sed 's/^deb /deb-src /'
        fi | sed -E 's/^Types: *deb *$/Types: deb-src/' | $SUDO tee "$src_list" >/dev/null
        case "$(head -c 4 "$src_list")" in
            deb-) $SUDO mv "$src_list" /etc/apt/sources.list.d/cfdemrun-deb-src.list ;;
        esac
        $SUDO apt-get update -q
    fi
    rm -rf "$foam_src" "$build/openfoam-dl"
    mkdir -p "$build/openfoam-dl"
    (cd "$build/openfoam-dl" && apt-get source --download-only -q openfoam \
        && dpkg-source --no-check -x openfoam_*.dsc "$foam_src" >/dev/null)
    rm -rf "$build/openfoam-dl"
    echo "setup: building wmake and the OpenFOAM include links (about a minute)"
    (
        set +eu
        export WM_PROJECT_DIR="$foam_src"
        # shellcheck disable=SC1091
        source "$foam_src/etc/bashrc" WM_MPLIB=SYSTEMOPENMPI WM_COMPILER=Gcc \
            WM_PRECISION_OPTION=DP WM_LABEL_SIZE=32 WM_COMPILE_OPTION=Opt
        set -e
        cd "$foam_src/wmake/src" && ./Allmake >/dev/null
        for lib in OpenFOAM finiteVolume meshTools fileFormats surfMesh dynamicMesh \
                   transportModels twoPhaseModels TurbulenceModels/turbulenceModels \
                   TurbulenceModels/incompressible OSspecific/POSIX sampling \
                   dynamicFvMesh; do
            [ -d "$foam_src/src/$lib" ] && "$foam_src/wmake/wmakeLnIncludeAll" "$foam_src/src/$lib" >/dev/null 2>&1 \
              || true
        done
    )
    touch "$foam_src/.ready"
fi
echo "setup: system ready (OpenFOAM sources in $foam_src)"
