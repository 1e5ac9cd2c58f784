#!/usr/bin/env bash
# Builds fmusim (the Modelica Association's FMU simulator, Reference-FMUs v0.0.39, vendored in
# third_party/fmusim with its BSD-2-Clause licence; patches in third_party/fmusim/README.md) into
# target/tools/fmusim/fmusim, against Debian's libraries: libsundials-dev 6.4 (CVODE), libxml2-dev,
# zlib1g-dev and libminizip-dev, built with cmake and cc. Installs those when missing (as root, after
# `apt-get update`; otherwise it names what to run). Prints the path of the binary.
#
# What is checked is the capability, not the package: the binary must simulate the FMU given as $1
# (default target/fmu/LiquidLoad.fmu, made by scripts/build_fmu.sh) in Co-Simulation and in Model
# Exchange under CVODE, to the load element's steady force -m f (docs/model.md section 10) under a
# constant specific force f = 2 m/s^2: force_y(30 s) = -2 liquid_mass_1 within 1e-4, and force_y at
# t = 0 not yet there (the liquid moved). A binary left from an older copy of the sources (a
# different checksum of third_party/fmusim) is rebuilt.
# (TANKER_FMUSIM_DIR replaces target/tools/fmusim and TANKER_APT_GET apt-get: for the tests.)
set -euo pipefail
cd "$(dirname "$0")/.."
apt_get=${TANKER_APT_GET:-apt-get}
src=third_party/fmusim
out=${TANKER_FMUSIM_DIR:-target/tools/fmusim}
exe=$out/fmusim
fmu=${1:-target/fmu/LiquidLoad.fmu}
packages="cmake make gcc libc6-dev libsundials-dev libxml2-dev zlib1g-dev libminizip-dev"

sources_sum() {
  (cd "$src" && find . -type f -print0 | LC_ALL=C sort -z | xargs -0 sha256sum) | sha256sum | cut -d' ' -f1
}

# fmusim on the FMU in one interface; the first and last force_y and the liquid mass.
steady() {
  local csv="$out/check_$1.csv"
  rm -f "$csv"
  "$exe" --interface-type "$1" --solver cvode --stop-time 30 --output-interval 0.01 \
    --start-value specific_force_y 2 --start-value specific_force_z 9.81 \
    --start-value slosh_damping_ratio 0.5 --start-value load_mode 2 \
    --output-variable force_y --output-variable liquid_mass_1 --output-file "$csv" "$fmu" || return 1
  awk -F, 'NR == 2 { f0 = $2 } END { t = $1; f = $2; m = $3
    ok = (t == 30 && m > 1000 && (f + 2 * m) ^ 2 <= (1e-4 * 2 * m) ^ 2 && (f0 + 2 * m) ^ 2 > (0.1 * m) ^ 2)
    printf "%s: t %s, force_y %s -> %s, -2 m = %s\n", (ok ? "ok" : "WRONG"), t, f0, f, -2 * m
    exit !ok }' "$csv"
}

capable() {
  [ -x "$exe" ] && [ "$(cat "$out/sources.sha256" 2>/dev/null)" = "$(sources_sum)" ] || return 1
  local it
  for it in cs me; do
    steady "$it" >"$out/check_$it.txt" 2>&1 || { cat "$out/check_$it.txt" >&2; return 1; }
  done
}

if [ ! -f "$fmu" ]; then
  echo "install_fmusim.sh: $fmu is missing (the capability check runs fmusim on it): run scripts/build_fmu.sh first" >&2
  exit 1
fi
if capable; then
  echo "$exe"
  exit 0
fi

have_libs() {
  command -v cmake >/dev/null 2>&1 && command -v make >/dev/null 2>&1 && command -v cc >/dev/null 2>&1 &&
    [ -f /usr/include/cvode/cvode.h ] && [ -f /usr/include/libxml2/libxml/parser.h ] &&
    [ -f /usr/include/zlib.h ] && [ -f /usr/include/minizip/unzip.h ]
}
if ! have_libs; then
  if [ "$(id -u)" != "0" ]; then
    echo "install_fmusim.sh: a build tool or library for fmusim is missing; as root run:" \
      "apt-get update && apt-get install -y --no-install-recommends $packages" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  "$apt_get" update -qq
  "$apt_get" install -y -qq --no-install-recommends $packages >/dev/null
fi

rm -rf "$out/build" "$exe"
mkdir -p "$out/build"
cmake -S "$src" -B "$out/build" -DCMAKE_BUILD_TYPE=Release >"$out/build.log" 2>&1 &&
  cmake --build "$out/build" -j 2 >>"$out/build.log" 2>&1 || {
  tail -30 "$out/build.log" >&2
  echo "install_fmusim.sh: building fmusim failed (log: $out/build.log)" >&2
  exit 1
}
cp "$out/build/fmusim" "$exe"
sources_sum >"$out/sources.sha256"
if ! capable; then
  echo "install_fmusim.sh: the fmusim just built does not simulate $fmu to its steady force (above)" >&2
  exit 1
fi
echo "$exe"
