"""A campaign's statistics table and plots (envelopes of retained histories, histograms)."""

from __future__ import annotations

import numpy as np

from .campaign import summary_names


def metric_names(ds):
    """The metric variables of a results Dataset (those with a `kind` attribute), in file order."""
    return [str(n) for n, v in ds.data_vars.items() if "kind" in v.attrs]


def _columns(ds):
    """(name, values over runs) of every summary worth a row, named as campaign.summary_names."""
    metrics = metric_names(ds)
    names = summary_names([str(p) for p in ds.parameter.values], [str(q) for q in ds.coordinate.values],
                          metrics)
    values = [ds.parameters.sel(parameter=p).values for p in ds.parameter.values]
    values += [ds.energy_drift.values, ds.momentum_drift.values]
    values += [ds.max_abs_coordinate.sel(coordinate=q).values for q in ds.coordinate.values]
    values += [ds[m].values for m in metrics]
    return list(zip(names, values))


def statistics_table(ds):
    """Mean, std and 5/50/95th percentiles of every summary over the runs that have it (a failed
    run has no drift or peak: NaN), with how many runs each row covers, as printable text."""
    cols = _columns(ds)
    width = max([len(n) for n, _ in cols] + [8])
    lines = [f"{'summary':<{width}} {'runs':>7} {'mean':>12} {'std':>12} {'p5':>12} {'p50':>12} {'p95':>12}"]
    for name, v in cols:
        v = v[np.isfinite(v)]
        if v.size == 0:
            lines.append(f"{name:<{width}} {0:>7} {'(no finite value)':>12}")
            continue
        p5, p50, p95 = np.percentile(v, [5, 50, 95])
        lines.append(f"{name:<{width}} {v.size:>7} {v.mean():12.6g} {v.std():12.6g} {p5:12.6g} {p50:12.6g} {p95:12.6g}")
    ok = int((ds.failed_step.values == 0).sum())
    lines.append(f"runs: {ds.sizes['run']}, ok {ok}, failed {ds.sizes['run'] - ok}")
    return "\n".join(lines)


def plot_campaign(ds, path, envelopes=(), histograms=()):
    """One image: an envelope (min-max and 5-95 % band, median) per retained state named in
    `envelopes`, then a histogram per summary named in `histograms` (as in statistics_table)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cols = dict(_columns(ds))
    for h in histograms:
        if h not in cols:
            raise ValueError(f"plots.histograms: '{h}' is not a summary (expected one of {', '.join(cols)})")
    for e in envelopes:
        if "states" not in ds or e not in ds.state.values:
            raise ValueError(f"plots.envelopes: '{e}' is not a retained state history (set retain.every)")
    n = len(envelopes) + len(histograms)
    fig, axes = plt.subplots(max(n, 1), 1, figsize=(7, 2.6 * max(n, 1)), squeeze=False)
    for ax, e in zip(axes[:, 0], envelopes):
        x = ds.states.sel(state=e).values
        t = ds.time.values
        ax.fill_between(t, np.nanmin(x, 0), np.nanmax(x, 0), alpha=0.2, label="min-max")
        ax.fill_between(t, *np.nanpercentile(x, [5, 95], axis=0), alpha=0.4, label="5-95 %")
        ax.plot(t, np.nanmedian(x, 0), lw=1, label="median")
        ax.set(title=e, xlabel="t, s")
        ax.legend(fontsize=7)
    for ax, h in zip(axes[len(envelopes):, 0], histograms):
        v = cols[h]
        ax.hist(v[np.isfinite(v)], bins=30)
        ax.set(title=h, ylabel="runs")
    fig.tight_layout()
    fig.savefig(path, format="png")  # PNG whatever the (temporary) name
    plt.close(fig)


def requirement_rows(ds, metrics, worst=3):
    """Per metric with a requirement: {metric, kind, units, requirement, passing, runs, fraction,
    interval (95 %, Clopper-Pearson), worst: [(run, value, {parameter: drawn value})]}. A failed
    run (NaN) counts as a run that does not pass."""
    from ._campaign_metrics import clopper_pearson
    rows = []
    params = [str(p) for p in ds.parameter.values]
    for m in metrics.values():
        if m.requirement is None:
            continue
        v = ds[m.name].values
        ok = m.requirement.passes(v)
        k, n = int(ok.sum()), int(v.size)
        order = np.argsort(m.requirement.margin(v), kind="stable")[:worst]  # least margin first
        rows.append({"metric": m.name, "kind": m.kind, "units": m.units, "requirement": m.requirement.text,
                     "passing": k, "runs": n, "fraction": k / n, "interval": clopper_pearson(k, n),
                     "worst": [(int(ds.run.values[i]), float(v[i]),
                                dict(zip(params, map(float, ds.parameters.values[i])))) for i in order]})
    return rows


def requirements_table(ds, metrics):
    """The requirements report as printable text (`--report`)."""
    rows = requirement_rows(ds, metrics)
    if not rows:
        return "requirements: none (no metric of the campaign has a requirement)"
    width = max(len(r["metric"]) for r in rows + [{"metric": "metric"}])
    lines = [f"{'metric':<{width}} {'requirement':>14} {'passing / runs':>16} {'fraction':>9} "
             f"{'95 % interval (Clopper-Pearson)':>32}"]
    for r in rows:
        req = f"{r['requirement']} {r['units']}"
        lo, hi = r["interval"]
        lines.append(f"{r['metric']:<{width}} {req:>14} {r['passing']:>7} / {r['runs']:<6} "
                     f"{r['fraction']:9.4f} {f'[{lo:.4f}, {hi:.4f}]':>32}")
    for r in rows:
        lines.append(f"worst runs of {r['metric']} ({r['requirement']} {r['units']}):")
        for run, value, drawn in r["worst"]:
            shown = " ".join(f"{p}={x:.6g}" for p, x in drawn.items())
            lines.append(f"  run {run}: {value:.6g}  {shown}".rstrip())
    lines.append("A failed run (no value) counts as not passing.")
    return "\n".join(lines)


def _most_explaining(ds, values, ranks=None):
    """(parameter, Spearman rho) of the dispersed value whose rank correlation with `values`
    is largest in magnitude (runs without a finite value left out: a failed run, a settling time
    that never came), or (None, nan). rho is scipy.stats.spearmanr's, computed as it does (the
    ranks' Pearson correlation by np.corrcoef) with each parameter ranked once: `ranks` (a dict)
    keeps them between metrics (scipy's own call per pair, its p-value included, took 0.44 s of
    a 10,000-run campaign's end for five metrics)."""
    from scipy.stats import rankdata
    keep = np.isfinite(values)
    best, rho = None, np.nan
    if keep.sum() < 3 or np.ptp(values[keep]) == 0:
        return best, rho
    ranks = {} if ranks is None else ranks
    key = keep.tobytes() if not keep.all() else None  # the usual case, every run finite: one key
    ry = rankdata(values[keep])
    for j, p in enumerate(ds.parameter.values):
        x = ds.parameters.values[keep, j]
        if np.ptp(x) == 0:
            continue
        if (j, key) not in ranks:
            ranks[(j, key)] = rankdata(x)
        r = np.corrcoef(np.column_stack((ranks[(j, key)], ry)), rowvar=False)[1, 0]
        if np.isfinite(r) and (best is None or abs(r) > abs(rho)):
            best, rho = str(p), float(r)
    return best, rho


def import_plotting():
    """Imports what the plots need (matplotlib with Agg, scipy.stats: about a second), on a thread
    while the workers compute, instead of after the last run."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot  # noqa: F401
    import scipy.stats  # noqa: F401


def plot_metrics(ds, path, metrics):
    """One image: per metric a histogram and an empirical CDF with the requirement line and a
    scatter against the dispersed value with the largest |Spearman rho|; then the envelope
    (min, median, max over runs) of the pointing error."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ms = [m for m in metrics.values() if m.name in ds]
    n = len(ms) + 1
    fig, axes = plt.subplots(n, 3, figsize=(13, 2.8 * n), squeeze=False)
    ranks = {}
    for row, m in zip(axes, ms):
        v = ds[m.name].values
        finite = np.sort(v[np.isfinite(v)])
        label = f"{m.name} ({m.kind}), {m.units}"
        other = v.size - finite.size
        row[0].hist(finite, bins=30)
        row[0].set(title=label + (f"; {other} runs not finite" if other else ""), ylabel="runs")
        # The CDF over every run: a run without a finite value is never reached on the axis.
        row[1].step(finite, np.arange(1, finite.size + 1) / v.size, where="post")
        row[1].set(title=f"empirical CDF of {m.name}", ylabel="fraction of runs", ylim=(0, 1.02))
        if m.requirement is not None:
            for ax in row[:2]:
                ax.axvline(m.requirement.value, color="r", ls="--", label=f"requirement {m.requirement.text}")
            row[1].legend(fontsize=7)
        p, rho = _most_explaining(ds, v, ranks)
        if p is None:
            row[2].text(0.5, 0.5, "no rank correlation\n(the metric or every dispersed value is constant)",
                        ha="center", va="center", transform=row[2].transAxes)
        else:
            row[2].scatter(ds.parameters.sel(parameter=p).values, v, s=6)
            row[2].set(xlabel=p, ylabel=m.name, title=f"Spearman rho = {rho:.3f}")
            if m.requirement is not None:
                row[2].axhline(m.requirement.value, color="r", ls="--")
    ax = axes[-1, 0]
    if "pointing_error" in ds:
        e, t = ds.pointing_error.values, ds.pointing_time.values
        ax.fill_between(t, np.nanmin(e, 0), np.nanmax(e, 0), alpha=0.3, label="min-max")
        ax.plot(t, np.nanmedian(e, 0), lw=1, label="median")
        ax.set(title="pointing error over the runs", xlabel="t, s", ylabel="deg")
        ax.legend(fontsize=7)
    for a in axes[-1, 1:]:
        a.axis("off")
    fig.tight_layout()
    fig.savefig(path, format="png")
    plt.close(fig)
