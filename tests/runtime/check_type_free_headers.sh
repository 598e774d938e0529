#!/usr/bin/env bash
# Adding an effector type changes the generated registry (and adds a header); every public header
# outside the typed few must not include any of that, so that files which only use them do not
# rebuild (docs/adding-an-effector.md). Usage: CXX INCLUDE_DIR... -- TYPED_HEADER...
set -euo pipefail
cxx=$1; shift
includes=(); while [[ $1 != -- ]]; do includes+=("-I$1"); shift; done; shift
typed=" $* "
root=${includes[0]#-I}
status=0 checked=0
for path in "$root"/backsub/*.h; do
  header=${path#"$root"/}
  [[ $typed == *" $header "* ]] && continue
  checked=$((checked + 1))
  deps=$(echo "#include <$header>" | "$cxx" -std=c++17 -M -x c++ - "${includes[@]}" | tr ' \\' '\n\n')
  per_type=$(grep '/backsub/generated/' <<<"$deps" | grep -v '/backsub/generated/common\.h$' || true)
  if [[ -n $per_type ]]; then
    echo "$header includes per-type generated code:"; echo "$per_type" | sed 's/^/  /'
    status=1
  fi
done
echo "$checked headers checked, typed by design:$typed"
[[ $checked -gt 10 ]] || { echo "too few headers found under $root/backsub"; exit 1; }
exit $status
