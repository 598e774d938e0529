"""Plots of a run: hub attitude and rates, every effector coordinate, and energy and momentum
drift on a log scale. Works on a Result or on the CLI's history CSV (`backsub simulate --out`)."""

import numpy as np

HUB_GROUPS = (("sigma_BN", "hub attitude sigma_BN (MRP)"), ("omega_BN_B", "hub rate omega_BN_B, rad/s"))
DRIFT_GROUPS = (("total_energy", "H_N", "total"), ("rotational_energy", "rotational_H_N", "rotational"))


def read_csv(path):
    """The CLI's history CSV as {column: array}."""
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    if data.shape[1] != len(header):
        raise ValueError(f"{path}: {data.shape[1]} values per row, {len(header)} columns in the header")
    return {name: data[:, i] for i, name in enumerate(header)}


def _relative_drift(values, reference):
    """|values - values[0]| / reference, zeros dropped to NaN (nothing to draw on a log axis)."""
    drift = np.abs(values - values[0]) / max(reference, np.finfo(float).tiny)
    return np.where(drift > 0, drift, np.nan)


def plot_columns(columns, path=None):
    """Draws the run described by {column name: values} (the CSV's names) and saves it to `path`."""
    import matplotlib.pyplot as plt

    from ._core import effector_types

    t = columns["t"]
    # An effector coordinate is a column whose rate "<name>_dot" is a column too; one panel per
    # type, since a spin angle in the thousands of radians would flatten a panel's deflection.
    coords = [n for n in columns if n + "_dot" in columns]
    groups = [(t_["list_name"], [n for n in coords if n.startswith(t_["list_name"] + "_")])
              for t_ in effector_types()]
    groups = [g for g in groups if g[1]]
    n_axes = 3 + len(groups)
    fig, axes = plt.subplots(n_axes, 1, figsize=(10, 3 * n_axes), sharex=True, constrained_layout=True)
    for ax, (prefix, title) in zip(axes[:2], HUB_GROUPS):
        for i in range(3):
            ax.plot(t, columns[f"{prefix}_{i}"], label=f"{prefix}[{i}]")
        ax.set_title(title)
        ax.legend(loc="upper right", fontsize="small")
        ax.grid(True, alpha=0.3)
    for ax, (list_name, names) in zip(axes[2:-1], groups):
        for name in names:
            ax.plot(t, columns[name], label=name[len(list_name) + 1:], linewidth=1)
        ax.set_title(f"{list_name} coordinates ({len(names)})")
        if len(names) <= 12:
            ax.legend(loc="upper right", fontsize="x-small", ncol=2)
        ax.grid(True, alpha=0.3)
    ax = axes[-1]
    for energy, momentum, label in DRIFT_GROUPS:
        e = columns[energy]
        h = np.stack([columns[f"{momentum}_{i}"] for i in range(3)], axis=1)
        h_norm = np.linalg.norm(h, axis=1)
        ax.semilogy(t, _relative_drift(e, abs(e[0])), label=f"{label} energy |E - E0| / |E0|")
        ax.semilogy(t, _relative_drift(h_norm, h_norm[0]), "--", label=f"{label} |H_N| drift / |H_N0|")
    ax.set_title("conservation drift (relative, log scale)")
    ax.set_xlabel("t, s")
    ax.legend(loc="lower right", fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    if path is not None:
        fig.savefig(path, dpi=100)
    return fig


def plot_csv(csv_path, path):
    """Renders the CLI's history CSV to an image file."""
    import matplotlib.pyplot as plt
    plt.close(plot_columns(read_csv(csv_path), path))
