# OpenFOAM v1912 environment matching Debian's `openfoam` build, for building
# against the source fetched by scripts/fetch_openfoam_source and for running.
# Usage:  . scripts/openfoam_env.sh     (bash; repo root is taken from this file's path)
# Debian's /usr/share/openfoam/etc/bashrc is not used: it needs bin/foamEtcFile,
# which the binary package lacks, so the variables are set here directly.

ICEFOAM_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export ICEFOAM_ROOT

_icefoam_src="$ICEFOAM_ROOT/build/_deps/openfoam/source"

# Platform/options as in Debian's debian/rules (installed libs are DP, Int32, Opt).
export WM_PROJECT=OpenFOAM WM_PROJECT_VERSION=v1912 FOAM_API=1912
export WM_ARCH=linux64 WM_COMPILER=Gcc WM_COMPILER_TYPE=system WM_COMPILER_LIB_ARCH=64
export WM_PRECISION_OPTION=DP WM_LABEL_SIZE=32 WM_LABEL_OPTION=Int32
export WM_COMPILE_OPTION=Opt WM_MPLIB=SYSTEMOPENMPI WM_OSTYPE=POSIX
export WM_OPTIONS=linux64GccDPInt32Opt
export FOAM_MPI=openmpi-system MPI_ARCH_PATH=/usr/lib/x86_64-linux-gnu/openmpi

# Project dir: the fetched source tree (wmake takes LIB_SRC from it); without it
# (run-only machine) the installed etc/ in /usr/share/openfoam.
if [ -d "$_icefoam_src/src/OpenFOAM" ]; then
    export WM_PROJECT_DIR="$_icefoam_src"
else
    export WM_PROJECT_DIR=/usr/share/openfoam
fi
export WM_DIR="$WM_PROJECT_DIR/wmake"
export WM_PROJECT_USER_DIR="$ICEFOAM_ROOT/build/openfoam"
export WM_THIRD_PARTY_DIR="$WM_PROJECT_DIR/ThirdParty"
export FOAM_SRC="$WM_PROJECT_DIR/src" FOAM_ETC="$WM_PROJECT_DIR/etc"
export FOAM_APP="$WM_PROJECT_DIR/applications"
export FOAM_SOLVERS="$FOAM_APP/solvers" FOAM_UTILITIES="$FOAM_APP/utilities"
export FOAM_TUTORIALS=/usr/share/doc/openfoam-examples/examples
export FOAM_APPBIN=/usr/bin FOAM_LIBBIN=/usr/lib FOAM_EXT_LIBBIN=/usr/lib
export FOAM_SITE_APPBIN="$ICEFOAM_ROOT/build/openfoam/bin" FOAM_SITE_LIBBIN="$ICEFOAM_ROOT/build/openfoam/lib"
export FOAM_USER_APPBIN="$ICEFOAM_ROOT/build/openfoam/bin"
export FOAM_USER_LIBBIN="$ICEFOAM_ROOT/build/openfoam/lib"
export FOAM_RUN="$ICEFOAM_ROOT/build/openfoam/run"

_icefoam_prepend() {   # _icefoam_prepend VAR dir: put dir first in VAR, once
    local cur="${!1:-}"
    case ":$cur:" in *":$2:"*) return 0 ;; esac
    export "$1=$2${cur:+:$cur}"
}
_icefoam_prepend PATH "$WM_DIR"
_icefoam_prepend PATH "$FOAM_USER_APPBIN"
_icefoam_prepend LD_LIBRARY_PATH "$FOAM_USER_LIBBIN"
unset -f _icefoam_prepend
unset _icefoam_src
