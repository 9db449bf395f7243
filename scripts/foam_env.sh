# Source me: the OpenFOAM build environment (wmake, headers) over Debian's installed libraries.
# Usage: source scripts/foam_env.sh BUILD_DIR
_foam_src="$(cd "${1:-build}" && pwd)/openfoam-src"
set +eu
source "$_foam_src/etc/bashrc" WM_MPLIB=SYSTEMOPENMPI WM_COMPILER=Gcc \
    WM_PRECISION_OPTION=DP WM_LABEL_SIZE=32 WM_COMPILE_OPTION=Opt
export FOAM_LIBBIN=/usr/lib FOAM_APPBIN=/usr/bin
export FOAM_USER_APPBIN="$(cd "${1:-build}" && pwd)/bin" FOAM_USER_LIBBIN="$(cd "${1:-build}" && pwd)/lib"
mkdir -p "$FOAM_USER_APPBIN" "$FOAM_USER_LIBBIN"
