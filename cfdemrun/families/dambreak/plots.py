"""PNG figures of a dam-break run, each with the measured curves drawn in where they exist."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from . import reference  # noqa: E402

T_LABEL = r"$T = t\,\sqrt{g/H}$"


def pressure_plot(path: Path, sim: pd.DataFrame, heights: list[float], measured: pd.DataFrame | None,
                  band: pd.DataFrame | None, label: str) -> None:
    n = len(heights)
    fig, axes = plt.subplots(n, 1, figsize=(7, 2.2 * n), sharex=True, squeeze=False)
    for k, ax in enumerate(axes[:, 0]):
        if measured is not None and k < len(reference.SENSOR_COLUMNS):
            ax.plot(measured["T"], measured[reference.SENSOR_COLUMNS[k]], color="0.6", lw=0.6,
                    label="Lobovsky 2014, one run")
        ax.plot(sim["T"], sim[f"pstar_S{k + 1}"], "C0", lw=1, label=label)
        if band is not None and k < len(band):
            row = band.iloc[k]
            ax.axhspan(row["pstar_2.5pct"], row["pstar_97.5pct"], color="C1", alpha=0.15,
                       label="peak 2.5-97.5 % (100 runs)")
        ax.set_ylabel(f"p* at {heights[k] * 1e3:g} mm")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7, loc="upper left")
    axes[-1, 0].set_xlabel(T_LABEL)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def levels_plot(path: Path, sim: pd.DataFrame, xs: list[float], measured: pd.DataFrame | None, label: str) -> None:
    n = len(xs)
    fig, axes = plt.subplots(n, 1, figsize=(7, 2.0 * n), sharex=True, squeeze=False)
    for k, ax in enumerate(axes[:, 0]):
        if measured is not None:
            for col in reference.level_columns(measured, k + 1):
                name = reference.campaign(col).replace("_", " ")
                ax.plot(measured["T"], measured[col], color="0.6", lw=0.8, label=f"measured {name}")
        ax.plot(sim["T"], sim[f"hstar_H{k + 1}"], "C0", lw=1, label=label)
        ax.set_ylabel(f"h/H at x={xs[k]:g} m")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
    axes[-1, 0].set_xlabel(T_LABEL)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def front_plot(path: Path, front: pd.DataFrame, x0_star: float, tank_star: float, label: str) -> None:
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(front["T"], front["front_star"], "C0", label=label)
    T = front["T"]
    ax.plot(T, (x0_star + 2 * T).clip(upper=tank_star), "k--", lw=1, label=r"Ritter: front speed $2\sqrt{gH}$")
    ax.axhline(tank_star, color="grey", lw=0.8)
    ax.set_xlabel(T_LABEL)
    ax.set_ylabel("surge front x / H")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def profiles_plot(path: Path, profiles: pd.DataFrame, length: float, height: float) -> None:
    groups = list(profiles.groupby("T", sort=True))
    n = max(len(groups), 1)
    fig, axes = plt.subplots(n, 1, figsize=(9, 1.9 * n), sharex=True, squeeze=False)
    for ax, (T, g) in zip(axes[:, 0], groups):
        for _, seg in g.groupby("segment"):
            ax.plot(seg["x"], seg["z"], "C0", lw=1)
        ax.set_xlim(0, length)
        ax.set_ylim(0, height)
        ax.set_aspect("equal")
        ax.text(0.99, 0.9, f"T = {T:g} (field at {g['T_field'].iloc[0]:.3f})", transform=ax.transAxes,
                ha="right", va="top", fontsize=8)
    axes[-1, 0].set_xlabel("x [m]")
    fig.supylabel("z [m]  (alpha = 0.5)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def volume_plot(path: Path, volume: pd.DataFrame) -> None:
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(volume["T"], volume["rel_error"], "C0")
    ax.set_xlabel(T_LABEL)
    ax.set_ylabel(r"$(V - V_0) / V_0$ water")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
