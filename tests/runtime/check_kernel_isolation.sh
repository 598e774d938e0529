#!/usr/bin/env bash
# A kernel object compiled with -mavx2 (or -mavx512f) must not hold AVX code the linker could keep
# for generic code: every inline (weak) function it defines outside its own renamed xsimd
# namespace must be free of VEX and EVEX instructions (every mnemonic v...) and of AVX-512's mask
# instructions (k...: no other x86 mnemonic starts with k) (docs/simd-dispatch.md).
# Usage: OBJECT NAMESPACE
set -euo pipefail
object=$1 namespace=$2
command -v objdump >/dev/null || { echo "objdump is missing (binutils)"; exit 1; }
shared=$(mktemp)
trap 'rm -f "$shared"' EXIT
nm -C --defined-only "$object" | awk '$2 == "W" { $1 = ""; $2 = ""; sub(/^  /, ""); print }' |
  grep -v -- "$namespace" >"$shared" || true
echo "$object: $(wc -l <"$shared") weak functions outside $namespace"
offenders=$(objdump -d -C --no-show-raw-insn "$object" | awk -v list="$shared" '
  BEGIN { while ((getline line < list) > 0) shared[line] = 1 }
  /^[0-9a-f]+ <.*>:$/ { name = substr($0, index($0, "<") + 1); sub(/>:$/, "", name); next }
  (name in shared) && /\t[vk][a-z0-9]+[ \t]/ { bad[name] = 1 }
  END { for (n in bad) print n }')
if [ -n "$offenders" ]; then
  echo "AVX instructions in weak functions another file may share:"
  echo "$offenders"
  exit 1
fi
