# Sourced by render.sh and test.sh: a virtual environment with the package, and a Vulkan adapter.
# As root, missing system packages are installed; otherwise the exact command to run is printed.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${WGPU_OCEAN_VENV:-$ROOT/.venv}"
PYTHON="${PYTHON:-python3}"

say() { echo "[wgpu-ocean setup] $*" >&2; }

need_system_packages() {
    # $1: why, rest: Debian/Ubuntu packages
    local why="$1"; shift
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
        say "$why: installing $*"
        export DEBIAN_FRONTEND=noninteractive
        apt-get update -qq >/dev/null
        apt-get install -y -qq "$@" >/dev/null
    else
        say "$why. Run this, then try again:"
        say "    sudo apt-get install -y $*"
        exit 1
    fi
}

if ! command -v "$PYTHON" >/dev/null; then
    need_system_packages "python3 not found" python3 python3-venv
fi
if ! "$PYTHON" -c 'import sys; sys.exit(sys.version_info < (3, 10))'; then
    say "$("$PYTHON" --version) is too old: Python 3.10 or newer is needed (set PYTHON=/path/to/python3.x)"
    exit 1
fi

if [ ! -x "$VENV/bin/python" ]; then
    if ! "$PYTHON" -m venv "$VENV" >/dev/null 2>&1; then
        rm -rf "$VENV"
        need_system_packages "python3 cannot create virtual environments" "python3-venv"
        "$PYTHON" -m venv "$VENV"
    fi
fi

# One environment for render, view and the tests; reinstalled only when the dependencies changed.
STAMP="$VENV/.wgpu-ocean-installed"
EXTRAS="all,test"
WANT="$( (cat "$ROOT/pyproject.toml"; echo "$EXTRAS") | sha256sum | cut -c1-16)"
if [ "$(cat "$STAMP" 2>/dev/null)" != "$WANT" ]; then
    say "installing the package and its dependencies into $VENV"
    "$VENV/bin/python" -m pip install -q --upgrade pip >/dev/null
    "$VENV/bin/python" -m pip install -q -e "$ROOT[$EXTRAS]"
    echo "$WANT" > "$STAMP"
fi

# A native-backend adapter (Vulkan, Metal, D3D12); without one, Mesa's software Vulkan (lavapipe).
if ! "$VENV/bin/python" - <<'PY' 2>/dev/null
import sys, wgpu
native = [a for a in wgpu.gpu.enumerate_adapters_sync() if a.info["backend_type"] != "OpenGL"]
sys.exit(0 if native else 1)
PY
then
    need_system_packages "no Vulkan adapter found" mesa-vulkan-drivers libvulkan1
fi

# wgpu-native warns on every start when this is unset; give it a private runtime folder.
if [ -z "${XDG_RUNTIME_DIR:-}" ]; then
    export XDG_RUNTIME_DIR="${TMPDIR:-/tmp}/wgpu-ocean-runtime-$(id -u)"
    mkdir -p -m 700 "$XDG_RUNTIME_DIR"
fi
