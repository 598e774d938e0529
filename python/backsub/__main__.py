"""python3 -m backsub plot HISTORY.csv -o RUN.png: the plots of a `backsub simulate --out` run."""

import argparse
import os
import sys


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m backsub", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    plot = sub.add_parser("plot", help="render a history CSV (hub attitude and rates, effector "
                                       "coordinates, energy and momentum drift)")
    plot.add_argument("history", help="CSV written by `backsub simulate --out`")
    plot.add_argument("-o", "--out", required=True, help="image file (.png, .pdf, .svg)")
    args = parser.parse_args(argv)

    import matplotlib
    matplotlib.use("Agg")  # a file, no window
    from .plot import plot_csv
    # Written under a temporary name and renamed when complete, like every backsub output.
    root, ext = os.path.splitext(args.out)
    tmp = f"{root}.tmp{os.getpid()}{ext}"
    try:
        plot_csv(args.history, tmp)
        os.replace(tmp, args.out)
    except (OSError, ValueError) as e:
        if os.path.exists(tmp):
            os.remove(tmp)
        print(f"backsub: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
