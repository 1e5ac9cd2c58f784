#!/usr/bin/env bash
# Installs what the Windows x86-64 build of the FMU and its test under wine need, when missing:
# Debian's rustc/cargo with the standard library's source (the rustup toolchains here carry only the
# Linux standard library, so the Windows one is built with -Z build-std), the mingw-w64 cross
# compiler and binutils, and wine64. Called by scripts/build_fmu.sh and scripts/test_windows.sh.
set -euo pipefail
have_all() {
  [ -x /usr/bin/rustc ] && [ -x /usr/bin/cargo ] && [ -d /usr/lib/rustlib/src/rust/library ] &&
    command -v x86_64-w64-mingw32-gcc >/dev/null 2>&1 && command -v x86_64-w64-mingw32-strip >/dev/null 2>&1 &&
    command -v strip >/dev/null 2>&1 && command -v unzip >/dev/null 2>&1 && [ -x /usr/lib/wine/wine64 ]
}
if have_all; then
  exit 0
fi
if [ "$(id -u)" != "0" ]; then
  echo "install_windows_toolchain.sh: missing; run as root or: apt-get install -y --no-install-recommends" \
    "rustc-web cargo-web rust-web-src gcc-mingw-w64-x86-64 binutils unzip wine64" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends rustc-web cargo-web rust-web-src gcc-mingw-w64-x86-64 binutils \
  unzip wine64 >/dev/null
have_all
