#!/usr/bin/env bash
# Installs every Debian package pronk needs to build, test and run its demo.
# Idempotent: packages already present are skipped; apt runs only when something is missing.
set -euo pipefail

PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config clang-format git
  # test and benchmark frameworks
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  # numerics, config
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev
  # planner
  coinor-libipopt-dev
  # sim
  libsimbody-dev libsundials-dev liburdfdom-dev
  # middleware and message generation
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools default-jre-headless
  python3-rosidl rosidl-tools python3-catkin-pkg python3-empy python3-lark
  # interop test (Cyclone DDS subscriber, types through idlc)
  cyclonedds-dev cyclonedds-tools
  # DDS-Security keystore tools and artifact checks (pronk security), openssl CLI in the tests
  libssl-dev openssl libtinyxml2-dev libxml2-utils
  # recorder
  libsqlite3-dev sqlite3
  # dashboards and plots
  python3 python3-dev python3-numpy python3-matplotlib python3-yaml pybind11-dev
  # network namespaces for DDS tests
  iproute2 util-linux procps
  # hardware-bridge VM test (kernel fetched with apt-get download)
  qemu-system-x86 busybox-static cpio kmod
  # containers check
  podman runc debootstrap docker-compose
  # hardware-bridge VM test: decompress .ko.xz modules of newer Debian kernels
  xz-utils
  # pronk foxglove (WebSocket server) and its Node.js test client (npm packages: tests/foxglove)
  libwebsocketpp-dev libasio-dev nodejs
)

# Debian ships npm as its own package; NodeSource's nodejs (which some machines have instead)
# bundles npm and conflicts with it, so ask for npm only when no npm is on PATH.
if ! command -v npm > /dev/null; then PACKAGES+=(npm); fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# The foxglove test client's npm packages (exact versions from tests/foxglove/package-lock.json).
npm_setup() {
  "$(dirname "$0")/../tests/foxglove/npm_setup.sh" || echo "install_deps: npm ci in tests/foxglove failed (foxglove tests will retry)"
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} packages present"
  npm_setup
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install_deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
npm_setup
