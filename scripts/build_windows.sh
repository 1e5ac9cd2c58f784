#!/usr/bin/env bash
# Cross-compiles the library for Windows x86-64 and prints the path of the DLL
# (<target dir>/windows/x86_64-win7-windows-gnu/release/tanker_slosh.dll, unstripped).
#
# The target is x86_64-win7-windows-gnu (tier 3, built with -Z build-std by Debian's rustc, linked
# by x86_64-w64-mingw32-gcc as .cargo/config.toml says): its standard library imports only DLLs of
# every Windows since 7 (no bcryptprimitives.dll, which Debian's wine 8 lacks), so the DLL tested
# under wine is the very DLL shipped, with no test-only shim. Only the library is built, without the
# command line's crates (--no-default-features). The Linux build keeps the rustup toolchain.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_windows_toolchain.sh
target=x86_64-win7-windows-gnu
tdir=$(cargo metadata --format-version 1 --no-deps | python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')
# Its own target dir: another rustc, so nothing of the Linux build could be reused anyway.
PATH=/usr/bin:$PATH RUSTC=/usr/bin/rustc RUSTC_BOOTSTRAP=1 CARGO_TARGET_DIR="$tdir/windows" \
  /usr/bin/cargo build --release --quiet --lib --no-default-features --target "$target" \
  -Z build-std=std,panic_unwind >&2
dll="$tdir/windows/$target/release/tanker_slosh.dll"
# Only Windows system DLLs: no MinGW runtime (libgcc_s, libwinpthread, libstdc++) a user would lack.
imports=$(x86_64-w64-mingw32-objdump -p "$dll" | sed -n 's/^[[:space:]]*DLL Name: //p' | tr 'A-Z' 'a-z' | sort -u)
for d in $imports; do
  case "$d" in
    kernel32.dll | ntdll.dll | msvcrt.dll | advapi32.dll | userenv.dll | ws2_32.dll | api-ms-win-*.dll) ;;
    *) echo "build_windows.sh: $dll imports $d, not a Windows system DLL" >&2; exit 1 ;;
  esac
done
echo "$dll"
