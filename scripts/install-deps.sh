#!/usr/bin/env bash
# Installs the Debian 12 packages ecpd builds against, only those that are missing.
# Used by both set-up commands (demo.sh, test.sh). Idempotent; uses sudo when not root.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libsimbody-dev        # Simbody 3.7: the multibody plant
  libsundials-dev       # SUNDIALS 6.4: CVODE / ARKODE (static archives are linked privately)
  libeigen3-dev         # Eigen 3.4: the controller's and verification's linear algebra
  liburdfdom-dev        # urdfdom 3.0: URDF parsing
  libtinyxml-dev        # TinyXML 2.6: the SRDF's <rotor_params> (armature)
  coinor-libipopt-dev   # Ipopt 3.11: auto-tuning
  libgtest-dev libbenchmark-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  libssl-dev            # SHA-256 of input files (report provenance)
  gnuplot-nox           # the report's plots
  pybind11-dev python3-pybind11 python3-dev   # the Python module ecpd (python/), for /usr/bin/python3
  python3-numpy python3-pytest python3-matplotlib python3-pandas   # its tests and examples/
  chromium              # --pdf (headless print-to-PDF) and the tests that render the reports
  poppler-utils         # the tests that render report.pdf's first page (pdftoppm, pdftotext)
  libnlopt-cxx-dev      # NLopt 2.7: ecpd falsify's derivative-free search
  libsqlite3-dev        # SQLite 3: ecpd falsify's run database (runs.sqlite, --resume)
  libboost-math-dev     # Boost.Math 1.74: the Clopper-Pearson bound (and Boost.Random's Sobol, header-only)
  libopenmpi-dev openmpi-bin   # Open MPI 4.1: mpirun -n N build/ecpd falsify ... (optional at build time)
  libmujoco-dev         # MuJoCo 2.2: bench/mujoco_bench's peer only (never a product dependency)
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "[deps] all ${#packages[@]} Debian packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "[deps] need root or sudo to install: ${missing[*]}" >&2; exit 2; }
  sudo="sudo"
fi
echo "[deps] installing: ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "[deps] done"
