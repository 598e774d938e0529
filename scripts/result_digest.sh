#!/usr/bin/env bash
# Every result the command line and the Python package produce from the committed scenarios,
# written to OUT_DIR with one sha256 per file in OUT_DIR/SHA256SUMS: run it before and after a
# refactor that must change no result, then `diff before/SHA256SUMS after/SHA256SUMS`.
# Usage: scripts/result_digest.sh BUILD_DIR OUT_DIR   (BUILD_DIR holds apps/backsub and python/)
# Wall-clock lines are dropped from the text summaries (they differ from run to run).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=$(cd "$1" && pwd); out=$2
mkdir -p "$out"; out=$(cd "$out" && pwd)
cli=$build/apps/backsub
py=${BACKSUB_PYTHON:-/usr/bin/python3}
cd "$here/scenarios"
for s in *.json; do
  n=${s%.json}
  for m in backsub householder-qr col-piv-qr lu ldlt; do
    "$cli" derivatives "$s" --method "$m" >"$out/$n.derivatives.$m.json"
  done
  "$cli" simulate "$s" --out "$out/$n.csv" --final "$out/$n.final.json" --json |
    "$py" -c 'import json,sys; d=json.load(sys.stdin); [d.pop(k, None) for k in list(d) if k.endswith("time_s") or "wall" in k or k == "outputs"]; print(json.dumps(d, sort_keys=True))' \
    >"$out/$n.summary.json"
  "$cli" linearize "$s" --json >"$out/$n.linearize.json" 2>/dev/null || echo "exit $?" >"$out/$n.linearize.json"
  "$cli" validate "$s" >"$out/$n.validate.txt" 2>&1 || true
done
# A batch from built-in dispersions, closed loop (the slew default), one and two threads, every
# instruction set this CPU runs (avx512 where Linux lists AVX-512 F, CD, DQ and BW: its dump then
# equals avx2's, which equals sse2's); the NetCDF files compared as their data (the global
# attributes hold times).
targets=(sse2 avx2)
flags=$(grep -m1 '^flags' /proc/cpuinfo)
if [[ " $flags " == *" avx512f "* && " $flags " == *" avx512cd "* && " $flags " == *" avx512dq "* &&
      " $flags " == *" avx512bw "* ]]; then
  targets+=(avx512)
fi
for simd in "${targets[@]}"; do
  "$cli" batch "$here/bench/closed_loop_default.json" --count 8 --seed 3 --threads 2 --simd "$simd" \
    --out "$out/batch.$simd.nc" >/dev/null
  "$py" - "$out/batch.$simd.nc" >"$out/batch.$simd.dump.txt" <<'PY'
import sys, numpy as np, netCDF4
with netCDF4.Dataset(sys.argv[1]) as d:
    for name in sorted(d.variables):
        v = d.variables[name][:]
        a = np.ma.getdata(v)
        print(name, a.shape, a.dtype, a.tobytes().hex() if a.dtype != object else repr(a.tolist()))
PY
  rm "$out/batch.$simd.nc"
done
# The Python package: a run, a linear model and a batch rollout, as their bytes.
PYTHONPATH="$build/python" "$py" - "$here" "$out" <<'PY'
import sys, numpy as np
import backsub
from backsub import _core
here, out = sys.argv[1], sys.argv[2]
def h(a): return np.ascontiguousarray(a).tobytes().hex()
with open(f"{out}/python.txt", "w") as f:
    sc = backsub.load(f"{here}/scenarios/panel_and_slosh.json")
    r = sc.simulate(duration=2.0, dt=0.01, output_every=10)
    f.write(f"t {h(r.t)}\nstates {h(r.states)}\ndiagnostics {h(r.diagnostics)}\n")
    f.write("state_names " + " ".join(sc.state_names) + "\n")
    lin = sc.linearize()
    f.write(f"A {h(lin.A)}\nB {h(lin.B)}\n")
    base = _core.System.load(f"{here}/bench/closed_loop_default.json")
    systems = [_core.with_overrides(base, '{"hub.mass": %d}' % m, "digest") for m in (700, 750, 800)]
    b = _core.batch_rollout(systems, threads=1)
    for k in sorted(b):
        v = b[k]
        f.write(f"{k} {h(v) if isinstance(v, np.ndarray) else v}\n")
PY
cd "$out"; sha256sum $(ls | grep -v SHA256SUMS) >SHA256SUMS
echo "result_digest: $(wc -l <SHA256SUMS) files in $out" >&2
