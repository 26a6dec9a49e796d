# Shared by demo.sh and test.sh: installs the Debian packages TubeVote needs,
# and only those that are missing. Source it, then call tubevote_setup.
TUBEVOTE_PACKAGES=(
  cmake g++ make pkg-config
  libinsighttoolkit5-dev libvtk9-dev libeigen3-dev
  libgtest-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev libnanoflann-dev zlib1g-dev
  libxml2-utils
  # tubevote render / --png: Debian's VTK draws through X11/GLX only; without
  # a display tubevote starts its own Xvfb with Mesa's software OpenGL.
  xvfb libgl1-mesa-dri
  snakemake
  # The Python package (Python/): pybind11, Debian's numpy, and pytest for its tests.
  pybind11-dev python3-dev python3-pybind11 python3-numpy python3-pytest
  # Examples/Python plots with matplotlib.
  python3-matplotlib
)
# Only the tests need these (test.sh installs them): Chromium loads the
# HTML reports headless (Testing/Report).
TUBEVOTE_TEST_PACKAGES=(
  chromium
)

tubevote_missing_packages() {
  local pkg missing=()
  for pkg in "$@"; do
    if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
      missing+=("$pkg")
    fi
  done
  echo "${missing[@]}"
}

tubevote_install() {
  local missing
  missing=$(tubevote_missing_packages "$@")
  if [ -z "$missing" ]; then
    return 0
  fi
  echo "Installing missing Debian packages: $missing"
  local sudo=""
  if [ "$(id -u)" != "0" ]; then
    if command -v sudo >/dev/null 2>&1; then sudo="sudo"; else
      echo "error: packages missing ($missing) and not root; install them with apt-get" >&2
      return 1
    fi
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  # shellcheck disable=SC2086
  $sudo apt-get install -y -qq --no-install-recommends $missing
}

tubevote_setup() {
  tubevote_install "${TUBEVOTE_PACKAGES[@]}" || return 1
  # The HTML report (Modules/Report) inlines three.js, fetched from the npm
  # registry at configure time (CMake/TubeVoteThreeJS.cmake). Any npm will
  # do: a Node.js from elsewhere (e.g. NodeSource's, which bundles npm)
  # conflicts with Debian's npm package, so the command is checked, not the
  # package.
  if ! command -v npm >/dev/null 2>&1; then
    tubevote_install npm
  fi
}

# Configure and build into $1 (default: build/) with extra CMake arguments.
tubevote_build() {
  local top build
  top=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
  build=${1:-$top/build}
  shift || true
  cmake -S "$top" -B "$build" -DCMAKE_BUILD_TYPE=Release "$@"
  cmake --build "$build" -j"$(nproc)"
}
