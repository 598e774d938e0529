"""Runs backsub_bench over the paper's grid and writes fig4.csv, the speed-up heatmaps (Fig. 4
against the full-matrix HouseholderQR baseline; the same against MuJoCo's mj_forward) and a
log-log plot of time against the number of effectors.

    /usr/bin/python3 bench/fig4.py --bench build/bench/backsub_bench --out bench/results
(or `cmake --build build --target fig4`). Progress is the benchmark's own line per case.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

METHODS = ["BackSubstitution", "FullMatrixHouseholderQR", "FullMatrixColPivQR", "FullMatrixLU",
           "FullMatrixLDLT"]
# The peer engine on the same spacecraft (docs/mujoco-peer.md): mj_forward, and only the stages
# the accelerations need.
PEERS = ["MuJoCoForward", "MuJoCoSmoothDynamics"]
# Back-substitution forced onto one SIMD path (BackSubstitution is the widest the CPU runs).
PATHS = ["BackSubstitution_scalar", "BackSubstitution_sse2", "BackSubstitution_avx2"]
ALL = METHODS + PEERS + PATHS


def run_benchmarks(bench: str, min_time: float) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "bench.json"
        cmd = [bench, f"--benchmark_min_time={min_time}", f"--benchmark_out={out}",
               "--benchmark_filter=^(" + "|".join(ALL) + ")/",
               "--benchmark_out_format=json"]
        print("running:", " ".join(cmd), file=sys.stderr)
        subprocess.run(cmd, check=True, stdout=sys.stderr)
        return json.loads(out.read_text())


def table(results: dict) -> dict:
    times = {}
    for b in results["benchmarks"]:
        parts = b["name"].split("/")
        if parts[0] in ALL and len(parts) == 3:
            assert b["time_unit"] == "ns"
            times[(int(parts[1]), int(parts[2]), parts[0])] = b["real_time"]
    return times


def write_csv(times: dict, path: Path):
    cells = sorted({(ns, np_) for ns, np_, _ in times})
    tmp = path.with_suffix(".tmp")
    with tmp.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["Ns", "Np", *[f"{m}_ns" for m in ALL], "speedup_householder_qr",
                    "speedup_ldlt", "speedup_mujoco", "speedup_mujoco_smooth"])
        for ns, np_ in cells:
            row = [times[(ns, np_, m)] for m in ALL]
            back_sub = row[0]
            speedups = [times[(ns, np_, m)] / back_sub for m in
                        ("FullMatrixHouseholderQR", "FullMatrixLDLT", *PEERS)]
            w.writerow([ns, np_, *[f"{t:.2f}" for t in row], *[f"{x:.3f}" for x in speedups]])
    tmp.replace(path)


def plot(times: dict, out: Path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    for other, title, name in [
            ("FullMatrixHouseholderQR", "Full-matrix HouseholderQR time / back-substitution time",
             "fig4_speedup.png"),
            ("MuJoCoForward", "MuJoCo mj_forward time / back-substitution time",
             "fig4_speedup_mujoco.png")]:
        speedup = np.array([[times[(ns, np_, other)] / times[(ns, np_, METHODS[0])]
                             for np_ in range(11)] for ns in range(11)])
        fig, ax = plt.subplots(figsize=(6.5, 5.2))
        image = ax.imshow(speedup, origin="lower", cmap="viridis")
        for ns in range(11):
            for np_ in range(11):
                ax.text(np_, ns, f"{speedup[ns, np_]:.0f}", ha="center", va="center", fontsize=6,
                        color="white" if speedup[ns, np_] < speedup.max() * 0.6 else "black")
        ax.set_xlabel("Np (slosh particles)")
        ax.set_ylabel("Ns (hinged panels)")
        ax.set_title(title)
        fig.colorbar(image, ax=ax, label="speed-up")
        fig.tight_layout()
        fig.savefig(out / name, dpi=130)
        plt.close(fig)

    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    diagonal = [n for n in range(0, 11)] + [20, 50, 100]
    for m in ALL:
        ax.loglog([2 * n + 1 for n in diagonal], [times[(n, n, m)] for n in diagonal], "o-",
                  label=m, markersize=3)
    ax.set_xlabel("number of effectors + 1 (Ns = Np)")
    ax.set_ylabel("time per derivative evaluation [ns]")
    ax.set_title("Scaling: back-substitution O(n), dense solvers O(n^3), MuJoCo")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "fig4_scaling.png", dpi=130)
    plt.close(fig)


def slope(points: list) -> float:
    """Least-squares slope of (n, t) pairs: the marginal cost of one more effector."""
    n = len(points)
    mx = sum(x for x, _ in points) / n
    my = sum(y for _, y in points) / n
    return sum((x - mx) * (y - my) for x, y in points) / sum((x - mx) ** 2 for x, _ in points)


def summary(times: dict) -> dict:
    """The issue's target quantities, for each back-substitution path."""
    out = {}
    for path in [METHODS[0], *PATHS]:
        if (10, 10, path) not in times:
            continue
        t = lambda ns, np_: times[(ns, np_, path)]
        out[path] = {
            "ns_10_10": t(10, 10),
            "householder_qr_over": times[(10, 10, "FullMatrixHouseholderQR")] / t(10, 10),
            "ldlt_over": times[(10, 10, "FullMatrixLDLT")] / t(10, 10),
            "mj_forward_over": times[(10, 10, "MuJoCoForward")] / t(10, 10),
            "ns_per_panel": slope([(k, t(k, 0)) for k in range(11)]),
            "ns_per_slosh": slope([(k, t(0, k)) for k in range(11)]),
            "ratio_50_50_over_10_10": t(50, 50) / t(10, 10),
        }
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--bench", required=True)
    parser.add_argument("--out", type=Path, default=Path("bench/results"))
    parser.add_argument("--min-time", type=float, default=0.05, help="seconds per case")
    args = parser.parse_args()
    results = run_benchmarks(args.bench, args.min_time)
    times = table(results)
    args.out.mkdir(parents=True, exist_ok=True)
    write_csv(times, args.out / "fig4.csv")
    plot(times, args.out)
    (args.out / "context.json").write_text(json.dumps(
        {"context": results["context"], "python": platform.python_version(),
         "host_cores": os.cpu_count(), "load_average": os.getloadavg(),
         "summary": summary(times)}, indent=2) + "\n")
    print(json.dumps(summary(times), indent=2))
    print(f"wrote {args.out}/fig4.csv, fig4_speedup.png, fig4_speedup_mujoco.png, "
          "fig4_scaling.png", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
