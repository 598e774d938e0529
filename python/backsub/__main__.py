"""python3 -m backsub plot HISTORY.csv -o RUN.png: the plots of a `backsub simulate --out` run.
python3 -m backsub campaign CAMPAIGN.json --out RESULTS [--scheduler ADDRESS] [--workers N]
[--batch-size B] [--report]: a Monte Carlo campaign (docs/campaign-format.md).
python3 -m backsub view SCENARIO.json --run RUN.csv --out PAGE.html [--frames N] [--magnify S]:
the 3D viewer page of a run (docs/viewer.md), as `backsub view` writes it;
python3 -m backsub view CAMPAIGN.json --campaign RESULTS --index I --out PAGE.html: run I of a
campaign (its history kept with retain.every)."""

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
    camp = sub.add_parser("campaign", help="run a Monte Carlo campaign on Dask (resumable)")
    camp.add_argument("campaign", help="campaign file (docs/campaign-format.md)")
    camp.add_argument("--out", required=True, help="results directory (created; resumed if present)")
    camp.add_argument("--scheduler", help="address of a running Dask scheduler (default: a LocalCluster)")
    camp.add_argument("--workers", type=int, help="LocalCluster worker processes (default: every core; "
                                                  "0: in this process, without Dask)")
    camp.add_argument("--batch-size", type=int, help="runs per task (default: the campaign's batch_size)")
    camp.add_argument("--no-progress", action="store_true", help="no progress bar")
    camp.add_argument("--report", action="store_true",
                      help="print the requirements table (pass fraction, 95 %% interval, worst runs); "
                           "on a finished folder nothing is computed again")
    view = sub.add_parser("view", help="write the 3D viewer page of a run (docs/viewer.md)")
    view.add_argument("scenario", help="the scenario file of the run (with --campaign: the campaign file)")
    view.add_argument("--run", help="CSV written by `backsub simulate SCENARIO --out`")
    view.add_argument("--campaign", help="a campaign's results directory (with --index)")
    view.add_argument("--index", type=int, help="the campaign run to draw")
    view.add_argument("--out", required=True, help="the page (.html)")
    view.add_argument("--frames", type=int, default=2000, help="frame budget (default 2000)")
    view.add_argument("--magnify", type=float, default=1.0,
                      help="draw spring deflections this many times larger (default 1)")
    args = parser.parse_args(argv)
    if args.command == "campaign":
        return _campaign(args)
    if args.command == "view":
        return _view(args)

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


def _campaign(args):
    from ._core import InputError
    from .campaign import load_campaign
    from ._campaign_run import DiskFullError, run_campaign, _write_atomic
    from ._campaign_report import import_plotting, plot_campaign, plot_metrics, requirements_table, statistics_table
    try:
        if args.workers is not None and args.workers < 0:
            raise InputError(f"--workers: must be >= 0, is {args.workers}")
        if args.batch_size is not None and args.batch_size < 1:
            raise InputError(f"--batch-size: must be >= 1, is {args.batch_size}")
        c = load_campaign(args.campaign)
        plots = c.doc.get("plots")
        results = run_campaign(c, args.out, args.scheduler, args.workers, args.batch_size,
                               progress=not args.no_progress,
                               meanwhile=import_plotting if plots or c.metrics else None)
        print(statistics_table(results))
        if plots:
            path = os.path.join(args.out, "plots.png")
            _write_atomic(path, lambda tmp: plot_campaign(results, tmp, plots.get("envelopes", ()),
                                                          plots.get("histograms", ())))
            print(f"plots       {path}")
        if c.metrics:
            path = os.path.join(args.out, "metrics.png")
            _write_atomic(path, lambda tmp: plot_metrics(results, tmp, c.metrics))
            print(f"metrics     {path}")
        if args.report:
            print(requirements_table(results, c.metrics))
        print(f"results     {os.path.join(args.out, 'results.nc')}")
    except DiskFullError as e:
        print(f"backsub: {e.strerror}", file=sys.stderr)
        return 1
    except (InputError, OSError, ValueError) as e:
        print(f"backsub: {e}", file=sys.stderr)
        return 2
    failed = results.run.values[results.failed_step.values > 0]
    if failed.size and not c.allow_failures:
        shown = ", ".join(str(int(r)) for r in failed[:10]) + (", ..." if failed.size > 10 else "")
        print(f"backsub: {failed.size} of {results.sizes['run']} runs failed (non-finite state): runs "
              f"{shown}; set \"allow_failures\": true in the campaign file when failures are expected",
              file=sys.stderr)
        return 1
    return 0


def _view(args):
    from ._core import InputError, view_csv
    try:
        if args.frames < 2:
            raise InputError(f"--frames: must be >= 2, is {args.frames}")
        if not (args.magnify > 0):
            raise InputError(f"--magnify: must be > 0, is {args.magnify}")
        if (args.run is None) == (args.campaign is None):
            raise InputError("view: give either --run RUN.csv or --campaign RESULTS --index I")
        if args.run is not None:
            if args.index is not None:
                raise InputError("view: --index goes with --campaign, not --run")
            size = view_csv(args.scenario, args.run, args.out, args.frames, args.magnify)
        else:
            if args.index is None:
                raise InputError("view: --campaign needs --index I (the run to draw)")
            from ._view import view_campaign_run
            size = view_campaign_run(args.scenario, args.campaign, args.index, args.out,
                                     args.frames, args.magnify)
    except (InputError, OSError) as e:
        print(f"backsub: {e}", file=sys.stderr)
        return 2
    print(f"wrote {args.out}: {size} bytes")
    return 0


def _exit(code):
    """Ends the process once the exit handlers have run and the streams are flushed, without
    Python's teardown of every module: unloading NumPy, xarray, matplotlib, SciPy and Dask took
    0.45 s at the end of each command (docs/benchmarks.md), and nothing of this process needs it
    (its files are closed, its cluster too)."""
    import atexit
    atexit._run_exitfuncs()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(int(code or 0))


if __name__ == "__main__":
    _exit(main())
