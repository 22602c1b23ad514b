#!/usr/bin/env bash
# Installs the Debian packages the project needs that are missing, then fetches libunicorn 2.1 (Debian trixie's
# binary packages) into the project-local prefix .deps/unicorn (scripts/fetch_unicorn.sh; the system's apt
# configuration is not touched). Safe to run again: it installs nothing when everything is there. Runs apt-get as
# root (directly, or through sudo) for the system packages.
set -euo pipefail
if [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then
  echo "usage: scripts/setup.sh"
  echo "Installs the Debian packages the project needs that are missing, and libunicorn 2.1 into .deps/unicorn"
  echo "(scripts/fetch_unicorn.sh; ADAS_UNICORN=system skips that). Idempotent."
  exit 0
fi

packages=(
  build-essential cmake ninja-build pkg-config git zip unzip
  libzip-dev libpugixml-dev nlohmann-json3-dev libcli11-dev
  libcivetweb-dev  # the live view's HTTP + WebSocket server (adas-cosim run --live)
  # FIP start-up authentication: HMAC-SHA256 and random nonces from OpenSSL's libcrypto (fip/src/auth.cpp)
  libssl-dev
  libgtest-dev libgmock-dev
  python3 python3-matplotlib
  # traffic (SUMO with libsumo/libtraci), vehicle (ODE, Eigen)
  sumo sumo-tools libeigen3-dev libode-dev
  # jemalloc for adas-cosim and the traffic tool: SUMO allocates on every step (cmake/adas_allocator.cmake)
  libjemalloc-dev
  # virtual platform and firmware
  libsystemc-dev libunicorn-dev gcc-arm-none-eabi libnewlib-arm-none-eabi gdb-multiarch qemu-system-arm
  # CAN traces: log2asc/canplayer read the candump files of the CAN bus (tests)
  can-utils
  # adas-cosim sweep --emit-jobs: the job list runs under GNU parallel (test_sweep runs it locally)
  parallel
  # the live view's end-to-end test drives the page in headless chromium (live_browser; skipped without it)
  chromium
  # libFuzzer targets of fuzz/ (scripts/fuzz.sh, the fuzz_<target> CTests; skipped without them)
  clang libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} Debian packages present"
else
  echo "setup: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -q
  $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# libunicorn 2.1 (4x faster guest code than bookworm's 2.0.1). Without it the build uses 2.0.1 and says so.
if ! bash "$(dirname "$0")/fetch_unicorn.sh"; then
  echo "setup: warning: libunicorn 2.1 could not be fetched (above); the build falls back to the system's" \
       "libunicorn 2.0.1, which runs guest code about 4x slower" >&2
fi
