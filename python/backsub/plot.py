"""Plots of a run: hub attitude and rates, every effector coordinate, and energy and momentum
drift on a log scale. Works on a Result or on the CLI's history CSV (`backsub simulate --out`)."""

import numpy as np

HUB_GROUPS = (("sigma_BN", "hub attitude sigma_BN (MRP)", "sigma_BN, 1"),
              ("omega_BN_B", "hub rate omega_BN_B", "omega_BN_B, rad/s"))
DRIFT_GROUPS = (("total_energy", "H_N", "total"), ("rotational_energy", "rotational_H_N", "rotational"))
# Closed-loop CSVs carry the work the inputs and the dampers did since t = 0 (docs/control.md).
WORK_COLUMNS = ("input_work", "damper_work")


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
    drift = np.abs(values - values[0]) / reference
    return np.where(drift > 0, drift, np.nan)


def _scale(values):
    """What a drift is relative to: |values[0]|, or the largest |value| of the run when it starts
    at zero (a hub at rest has no momentum to divide by)."""
    first = abs(values[0])
    return first if first > 0 else max(float(np.max(np.abs(values))), np.finfo(float).tiny)


def _coordinate_label(name, list_name):
    """"hinged_rigid_bodies_3_theta" -> "hinged_rigid_bodies[3].theta": the scenario's spelling."""
    index, _, coordinate = name[len(list_name) + 1:].partition("_")
    return f"{list_name}[{index}].{coordinate}"


def plot_columns(columns, path=None):
    """Draws the run described by {column name: values} (the CSV's names) and saves it to `path`."""
    import matplotlib.pyplot as plt

    from ._types import effector_types

    t = columns["t"]
    # An effector coordinate is a column whose rate "<name>_dot" is a column too; one panel per
    # type for the coordinates and one for their rates (a wheel's angle grows without bound, its
    # speed is what reads), since a spin angle in the thousands of radians would flatten a panel's
    # deflection.
    coords = [n for n in columns if n + "_dot" in columns]
    groups = [(t_, [n for n in coords if n.startswith(t_["list_name"] + "_")]) for t_ in effector_types()]
    groups = [g for g in groups if g[1]]
    n_axes = 3 + 2 * len(groups)
    fig, axes = plt.subplots(n_axes, 1, figsize=(10, 3 * n_axes), sharex=True, constrained_layout=True)
    for ax, (prefix, title, ylabel) in zip(axes[:2], HUB_GROUPS):
        for i in range(3):
            ax.plot(t, columns[f"{prefix}_{i}"], label=f"{prefix}[{i}]")
        ax.set(title=title, ylabel=ylabel)
        ax.legend(loc="upper right", fontsize="small")
        ax.grid(True, alpha=0.3)
    for k, (type_, names) in enumerate(groups):
        list_name = type_["list_name"]
        # The type's declared units (the model file's, through manifest.json); a type whose
        # coordinates mix angles and lengths names both.
        fields = type_["coordinate_fields"]
        for ax, suffix, what, key in ((axes[2 + 2 * k], "", "coordinates", "units"),
                                      (axes[3 + 2 * k], "_dot", "rates", "rate_units")):
            units = " or ".join(dict.fromkeys(f[key] for f in fields))
            for name in names:
                ax.plot(t, columns[name + suffix], label=_coordinate_label(name, list_name) + suffix, linewidth=1)
            ax.set(title=f"{list_name} {what} ({len(names)})", ylabel=f"{what}, {units}")
            if len(names) <= 12:
                ax.legend(loc="upper right", fontsize="x-small", ncol=2)
            ax.grid(True, alpha=0.3)
    ax = axes[-1]
    works = all(w in columns for w in WORK_COLUMNS)
    for energy, momentum, label in DRIFT_GROUPS:
        e = columns[energy]
        h = np.stack([columns[f"{momentum}_{i}"] for i in range(3)], axis=1)
        h_norm = np.linalg.norm(h, axis=1)
        if works and energy == "total_energy":
            # E(t) - E(0) = input work + damper work (gravity is in E): what is left is numerical.
            exchanged = columns["input_work"] + columns["damper_work"]
            ax.semilogy(t, _relative_drift(e - exchanged, _scale(e)),
                        label=f"{label} energy, numerical: |E - E0 - W_in - W_damp|")
            for w in WORK_COLUMNS:
                ax.semilogy(t, _relative_drift(columns[w], _scale(e)), ":", label=f"{w} (physical)")
        else:
            ax.semilogy(t, _relative_drift(e, _scale(e)), label=f"{label} energy |E - E0|")
        ax.semilogy(t, _relative_drift(h_norm, _scale(h_norm)), "--", label=f"{label} |H_N| drift")
    ax.set(title="conservation drift, relative to the initial value (to the run's largest when that is 0)" +
           ("" if works else "; includes damping losses and external work, if any"),
           xlabel="t, s", ylabel="relative drift, 1")
    ax.legend(loc="lower right", fontsize="small")
    ax.grid(True, which="both", alpha=0.3)
    if path is not None:
        fig.savefig(path, dpi=100)
    return fig


def plot_csv(csv_path, path):
    """Renders the CLI's history CSV to an image file."""
    import matplotlib.pyplot as plt
    plt.close(plot_columns(read_csv(csv_path), path))
