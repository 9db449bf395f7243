"""PNG figures of a run, each next to its reference where one exists."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402


def runout_plot(path: Path, runout: pd.DataFrame, label: str, reference: float | None,
                reference_label: str, regimes: tuple[float, float] | None, ylabel: str,
                band: tuple[float, float] | None = None, band_label: str = "") -> None:
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(runout["T"], runout["runout"], "o-", ms=3, label=label)
    if band is not None:
        ax.axhspan(*band, color="grey", alpha=0.15, label=band_label)
    if reference is not None:
        ax.axhline(reference, color="k", ls="--", lw=1, label=reference_label)
    if regimes:
        for k, T in enumerate(regimes):
            ax.axvline(T, color="grey", ls=":", lw=1, label="" if k else "regimes: fitted front speed")
        ymax = ax.get_ylim()[1]
        for x, txt in ((regimes[0] / 2, "accel."), (sum(regimes) / 2, "steady"),
                       (regimes[1] + 0.6, "decel.")):
            ax.text(x, 0.95 * ymax, txt, ha="center", va="top", fontsize=8, color="grey")
    ax.set_xlabel(r"$T = t / \sqrt{h_0 / g}$")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def profiles_plot(path: Path, profiles: pd.DataFrame, floor: tuple[np.ndarray, np.ndarray] | None) -> None:
    fig, ax = plt.subplots(figsize=(7, 3.2))
    for label, g in profiles.groupby("label", sort=False):
        ax.plot(g["x"], g["height"], label=label)
    if floor is not None:
        ax.plot(*floor, "k-", lw=1)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("surface height [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def velocity_plot(path: Path, grid: pd.DataFrame, cell: float, title: str) -> None:
    fig, ax = plt.subplots(figsize=(7, 3))
    sc = ax.scatter(grid["x"], grid["z"], c=grid["speed"], s=8, marker="s", cmap="viridis")
    moving = grid[grid["yielded"]]
    ax.quiver(moving["x"], moving["z"], moving["vx"], moving["vz"], scale_units="xy",
              scale=max(np.hypot(moving["vx"], moving["vz"]).max(), 1e-9) / (2 * cell), width=0.002)
    _finish_xz(fig, ax, sc, "|v| [m/s]", title, path)


def forces_plot(path: Path, contacts: pd.DataFrame, title: str) -> None:
    fig, ax = plt.subplots(figsize=(7, 3))
    order = np.argsort(contacts["fn"].values)
    c = contacts.iloc[order]
    sc = ax.scatter(c["x"], c["z"], c=c["fn"], s=2, cmap="inferno_r")
    _finish_xz(fig, ax, sc, "normal contact force [N]", title, path)


def _finish_xz(fig, ax, mappable, label: str, title: str, path: Path) -> None:
    """Colour bar, equal axes in the x-z plane, save and close."""
    fig.colorbar(mappable, ax=ax, label=label)
    ax.set_aspect("equal")
    ax.set_title(title, fontsize=9)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def surfaces_plot(path: Path, grains: pd.DataFrame, water: pd.DataFrame,
                  floor: tuple[np.ndarray, np.ndarray] | None) -> None:
    """Granular surface (solid lines) and water surface (dashed) at the same times."""
    fig, ax = plt.subplots(figsize=(7, 3.5))
    for k, (label, g) in enumerate(water.groupby("label", sort=False)):
        colour = f"C{k}"
        ax.plot(g["x"], g["z_surface"], "--", color=colour, lw=1)
        mass = grains[grains["label"] == label]
        ax.plot(mass["x"], mass["height"], "-", color=colour, label=label)
    if floor is not None:
        ax.plot(*floor, "k-", lw=1)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("height [m]")
    ax.set_title("granular surface (solid) and water surface (dashed)", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def fluid_velocity_plot(path: Path, grid: pd.DataFrame, cell: float, grains: pd.DataFrame, title: str) -> None:
    """Water speed and direction, with the granular surface drawn over it."""
    fig, ax = plt.subplots(figsize=(7, 3))
    sc = ax.scatter(grid["x"], grid["z"], c=grid["speed"], s=6, marker="s", cmap="viridis")
    step = max(1, len(grid) // 1500)
    q = grid.iloc[::step]
    ax.quiver(q["x"], q["z"], q["ux"], q["uz"], scale_units="xy",
              scale=max(q["speed"].max(), 1e-9) / (3 * cell), width=0.0015)
    ax.plot(grains["x"], grains["height"], "w-", lw=1.2)
    _finish_xz(fig, ax, sc, "|u| water [m/s]", title, path)


def finish_time_series(fig, ax, path: Path, ylabel: str, title: str, xlabel: str = r"$T = t / \sqrt{H_0 / g}$",
                       legend_loc: str = "best") -> None:
    """Curves against T about a zero line: labels, grid, legend, title, save and close."""
    ax.axhline(0, color="k", lw=0.6)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc=legend_loc)
    ax.set_title(title, fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def runout_compare_plot(path: Path, curves: list[tuple[str, pd.DataFrame]], ylabel: str) -> None:
    """Runout against T of several runs on the same axes (dry vs submerged, frictions...)."""
    fig, ax = plt.subplots(figsize=(6, 4))
    for label, runout in curves:
        ax.plot(runout["T"], runout["runout"], "-", lw=1.5, label=label)
    ax.set_xlabel(r"$T = t / \sqrt{h_0 / g}$")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
