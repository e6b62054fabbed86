#!/usr/bin/env bash
# Installs every Debian 12 package gibench needs to build, test and benchmark
# (with --fuzz, also clang-14 and libFuzzer for scripts/fuzz.sh; with --slurm, also Slurm
# and munge for tests/slurm_test.sh, which starts its own single-node cluster; with
# --mitsuba, also libLLVM 19 and python3-venv, and Mitsuba 3 from PyPI, at pinned versions,
# in the virtual environment .venv-mitsuba of the source tree, for the peer renderer
# `mitsuba:path` and scripts/bench-peer.sh, docs/peers.md).
# Idempotent: packages already present are skipped, apt-get update runs only when something
# is missing. Needs root (or sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libembree-dev libtbb-dev
  libopenimageio-dev libopenexr-dev zlib1g-dev
  libglm-dev nlohmann-json3-dev
  libtinyobjloader-dev libcli11-dev libfmt-dev libxxhash-dev libpcg-cpp-dev libnanoflann-dev
  libpugixml-dev  # Mitsuba 3 XML scenes (common/mitsuba_xml_document.h)
  libgtest-dev libbenchmark-dev
  clang-format
  python3
  python3-jsonschema  # tests/json_schemas_test.py: outputs against docs/schemas/
  chromium  # headless, for the report's browser test (tests/browser_test.sh)
)

# scripts/fuzz.sh also needs clang and libFuzzer.
if [[ "${1:-}" == "--fuzz" ]]; then
  packages+=(clang-14 libclang-rt-14-dev)
fi
if [[ "${1:-}" == "--slurm" ]]; then
  packages+=(slurm-wlm munge)
fi
if [[ "${1:-}" == "--mitsuba" ]]; then
  packages+=(libllvm19 python3-venv)  # Dr.Jit's LLVM back end; venv for the PyPI packages
fi

# Mitsuba 3 from PyPI (after the Debian packages, which it needs), at the versions
# docs/peers.md measured with.
install_mitsuba_venv() {
  local venv
  venv="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/.venv-mitsuba"
  if "$venv/bin/python" -c "import mitsuba, drjit; assert mitsuba.__version__ == '3.9.1'" \
      2>/dev/null; then
    echo "setup: Mitsuba 3.9.1 already in $venv"
    return
  fi
  echo "setup: installing Mitsuba 3 into $venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check \
    mitsuba==3.9.1 drjit==1.5.0 numpy==2.4.6
}

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages already installed"
  if [[ "${1:-}" == "--mitsuba" ]]; then install_mitsuba_venv; fi
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
if [[ "${1:-}" == "--mitsuba" ]]; then install_mitsuba_venv; fi
