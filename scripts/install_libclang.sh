#!/usr/bin/env bash
# Installs libclang (needed by the `fmi` dev-dependency, whose fmi-sys runs bindgen) when it is missing.
# Call it from scripts/test.sh before `cargo test`.
set -euo pipefail
have_libclang() {
  # libclang.so or libclang-N.so (not libclang-cpp, which bindgen cannot use).
  ldconfig -p 2>/dev/null | grep -Eq 'libclang(-[0-9.]+)?\.so' && return 0
  ls /usr/lib/llvm-*/lib/libclang.so* >/dev/null 2>&1
}
if have_libclang; then
  exit 0
fi
if [ "$(id -u)" != "0" ]; then
  echo "install_libclang.sh: libclang is missing; run as root or: apt-get install -y libclang-dev" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq libclang-dev >/dev/null
have_libclang
