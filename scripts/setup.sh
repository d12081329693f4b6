#!/usr/bin/env bash
# One-stop set-up on Debian 12: install what is missing, build, then either run the default job
# on 2 MPI ranks (`setup.sh run`) or run the whole test suite (`setup.sh test`).
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config libopenmpi-dev openmpi-bin petsc-dev libhdf5-openmpi-dev
          libmetis-dev libgtest-dev python3-h5py python3-matplotlib python3-numpy)

# The test path also opens snapshots in ParaView (tests/snapshot_paraview.sh); xvfb lets
# scripts/render_snapshot.py render without a display.
test_packages=(paraview xvfb)

install_missing() {
  local missing=()
  for p in "${packages[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return
  echo "installing: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}"
}

build() {
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
  cmake --build build -j "$(nproc)"
}

# Open MPI refuses root without these; 2 ranks may exceed the cores of a small machine.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1

# Debian's python3 carries matplotlib and h5py; prefer it over another python3 on PATH.
py=python3
[ -x /usr/bin/python3 ] && py=/usr/bin/python3

case "${1:-}" in
  run)
    install_missing
    build
    mpiexec -n 2 build/gransph -options_file inputs/thesis-silo-3d.opts
    "$py" scripts/plot_silo.py out/thesis-silo-3d
    ;;
  test)
    install_missing "${test_packages[@]}"
    build
    ctest --test-dir build --output-on-failure
    ;;
  *)
    echo "usage: $0 run|test" >&2
    exit 2
    ;;
esac
