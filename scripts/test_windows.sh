#!/usr/bin/env bash
# Tests the Windows x86-64 binary of the packaged FMU for real: compiles the C FMI host
# (tests/c/fmi2_host.c) with mingw-w64, unpacks target/fmu/TankerSlosh.fmu and runs the host under
# wine against binaries/win64/TankerSlosh.dll from the archive, once per interface (cs, me) that
# modelDescription.xml declares, and compares its results with the same host on binaries/linux64. Installs what it needs (scripts/install_windows_toolchain.sh);
# packages the FMU first when it is missing (scripts/build_fmu.sh).
#   usage: scripts/test_windows.sh [cs|me ...]   (default: cs me)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_windows_toolchain.sh
[ -f target/fmu/TankerSlosh.fmu ] || bash scripts/build_fmu.sh
out=target/windows-test
rm -rf "$out/fmu" && mkdir -p "$out/fmu"
unzip -q -o target/fmu/TankerSlosh.fmu -d "$out/fmu"
dll="$out/fmu/binaries/win64/TankerSlosh.dll"
[ -f "$dll" ] || { echo "test_windows.sh: the archive has no binaries/win64/TankerSlosh.dll" >&2; exit 1; }
# The DLL imports only Windows system DLLs (no MinGW runtime DLL a user would not have).
imports=$(x86_64-w64-mingw32-objdump -p "$dll" | sed -n 's/^[[:space:]]*DLL Name: //p' | tr 'A-Z' 'a-z' | sort -u)
echo "  $dll imports: $(echo $imports)"
for d in $imports; do
  case "$d" in
    kernel32.dll | ntdll.dll | msvcrt.dll | advapi32.dll | userenv.dll | ws2_32.dll | api-ms-win-*.dll) ;;
    *) echo "test_windows.sh: the DLL imports $d, not a Windows system DLL" >&2; exit 1 ;;
  esac
done
if x86_64-w64-mingw32-objdump -h "$dll" | grep -q '\.debug'; then
  echo "test_windows.sh: the packaged DLL carries debug sections" >&2
  exit 1
fi
x86_64-w64-mingw32-gcc -std=c99 -Wall -Wextra -Werror -pedantic -O1 tests/c/fmi2_host.c -lm -o "$out/fmi2_host.exe"
command -v cc >/dev/null 2>&1 || { apt-get update -qq && apt-get install -y -qq gcc libc6-dev >/dev/null; }
cc -std=c99 -Wall -Wextra -Werror -pedantic -O1 -D_POSIX_C_SOURCE=200809L tests/c/fmi2_host.c -ldl -lm -o "$out/fmi2_host"
export WINEPREFIX="$PWD/$out/wineprefix" WINEDEBUG=-all
mkdir -p "$WINEPREFIX"
ifaces=("$@")
[ ${#ifaces[@]} -gt 0 ] || ifaces=(cs me)
ran=0
for i in "${ifaces[@]}"; do
  case "$i" in
    cs) element=CoSimulation ;;
    me) element=ModelExchange ;;
    *) echo "test_windows.sh: unknown interface $i (cs or me)" >&2; exit 2 ;;
  esac
  if ! grep -q "<$element" "$out/fmu/modelDescription.xml"; then
    echo "  $i: skipped: modelDescription.xml has no <$element>"
    continue
  fi
  echo "  $i: fmi2_host.exe under wine"
  /usr/lib/wine/wine64 "$out/fmi2_host.exe" "$out/fmu" "$i" | tee "$out/win64_$i.txt"
  # The same host built for Linux against binaries/linux64 of the same archive: the two binaries
  # agree (same source; the C runtimes' sin/cos may differ in the last bit, so to 1e-9).
  "$out/fmi2_host" "$out/fmu" "$i" 2>/dev/null >"$out/linux64_$i.txt"
  python3 - "$out/win64_$i.txt" "$out/linux64_$i.txt" "$i" <<'PY'
import re, sys
pat = r"roll_angle a = (\S+) b = (\S+)" if sys.argv[3] == "cs" else r"me lift_time = (\S+)"
w, l = ([float(x) for x in re.search(pat, open(f).read()).groups()] for f in sys.argv[1:3])
assert all(abs(x - y) <= 1e-9 * abs(y) for x, y in zip(w, l)), f"win64 {w} vs linux64 {l}"
print(f"  win64 and linux64 agree ({sys.argv[3]}): {w} vs {l}")
PY
  ran=$((ran + 1))
done
[ "$ran" -gt 0 ] || { echo "test_windows.sh: no interface ran" >&2; exit 1; }
echo "Windows (wine) passed"
