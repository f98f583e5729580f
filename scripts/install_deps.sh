#!/usr/bin/env bash
# Installs the Debian packages pronk needs, for what is about to run:
#   install_deps.sh demo    build + run the demo (`make build`, `make demo`)
#   install_deps.sh bench   demo + the benchmarks' optional peers (`make bench`)
#   install_deps.sh [test]  everything: demo + every test's tools (`make test`, .ci/run, the
#                           container images); the default
#   install_deps.sh --list PROFILE   prints the profile's packages, installs nothing
# Idempotent: packages already present are skipped; apt runs only when something is missing.
set -euo pipefail

# Build (configure + compile every component) and run the demo.
DEMO_PACKAGES=(
  # toolchain
  build-essential cmake ninja-build pkg-config
  # test framework (CMake requires GTest at configure time; the tests are built with the rest)
  googletest libgtest-dev libgmock-dev
  # numerics, config
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  # planner
  coinor-libipopt-dev
  # sim
  libsimbody-dev libsundials-dev liburdfdom-dev
  # middleware and message generation (fastddsgen runs on the JRE at build time)
  libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless
  python3-rosidl rosidl-tools python3-catkin-pkg python3-empy python3-lark
  # DDS-Security keystore tools (pronk security), recorder
  libssl-dev libtinyxml2-dev libsqlite3-dev
  # dashboards, plots, the demo report
  python3 python3-dev python3-numpy python3-matplotlib python3-yaml pybind11-dev
  # pronk foxglove (WebSocket server)
  libwebsocketpp-dev libasio-dev
)
# Benchmarks' optional peers.
BENCH_PACKAGES=(
  # sim peer benchmark (bench_sim_mujoco; the build works without it)
  libmujoco-dev libbenchmark-dev
)
# Only the tests (and the developer tools CI runs) need these.
TEST_PACKAGES=(
  clang-format git
  fastdds-tools
  # interop test (Cyclone DDS subscriber, types through idlc)
  cyclonedds-dev cyclonedds-tools
  # DDS-Security artifact checks, recorder checks
  openssl libxml2-utils sqlite3
  # network namespaces for DDS tests
  iproute2 util-linux procps
  # hardware-bridge VM test (kernel fetched with apt-get download)
  qemu-system-x86 busybox-static cpio kmod
  # containers check
  podman runc debootstrap docker-compose
  # hardware-bridge VM test: decompress .ko.xz modules of newer Debian kernels
  xz-utils
  # the Foxglove test client (npm packages: tests/foxglove)
  nodejs
)

list_only=0
if [ "${1:-}" = "--list" ]; then list_only=1; shift; fi
PROFILE=${1:-test}
case "$PROFILE" in
  demo) PACKAGES=("${DEMO_PACKAGES[@]}") ;;
  bench) PACKAGES=("${DEMO_PACKAGES[@]}" "${BENCH_PACKAGES[@]}") ;;
  test) PACKAGES=("${DEMO_PACKAGES[@]}" "${BENCH_PACKAGES[@]}" "${TEST_PACKAGES[@]}") ;;
  *) echo "install_deps: unknown profile '$PROFILE' (demo, bench, test)" >&2; exit 2 ;;
esac
if [ "$list_only" = 1 ]; then printf '%s\n' "${PACKAGES[@]}"; exit 0; fi

# Debian ships npm as its own package; NodeSource's nodejs (which some machines have instead)
# bundles npm and conflicts with it, so ask for npm only when no npm is on PATH.
if [ "$PROFILE" = test ] && ! command -v npm > /dev/null; then PACKAGES+=(npm); fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# The foxglove test client's npm packages (exact versions from tests/foxglove/package-lock.json).
npm_setup() {
  [ "$PROFILE" = test ] || return 0
  "$(dirname "$0")/../tests/foxglove/npm_setup.sh" || echo "install_deps: npm ci in tests/foxglove failed (foxglove tests will retry)"
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps ($PROFILE): all ${#PACKAGES[@]} packages present"
  npm_setup
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install_deps ($PROFILE): installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
npm_setup
