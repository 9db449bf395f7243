"""Scene 4 figure: height and vertical velocity of the bead, solver against the ODE."""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def trajectory_plot(path: Path, table: np.ndarray, surface: float, v_terminal: float, label: str,
                    title: str = "", band: tuple[float, float] | None = None) -> None:
    """table columns: t, z, w, z_analytic, w_analytic (trajectory.csv); band: the terminal
    velocity's tolerance [m/s], drawn in."""
    t_ms = 1e3 * table[:, 0]
    fig, (ax_z, ax_w) = plt.subplots(1, 2, figsize=(10, 4))
    ax_z.plot(t_ms, 1e3 * table[:, 1], label=label)
    ax_z.plot(t_ms, 1e3 * table[:, 3], "k--", lw=1, label="ODE, same drag law")
    ax_z.axhline(1e3 * surface, color="tab:blue", ls=":", lw=1, label="free surface")
    ax_z.set_xlabel("t [ms]")
    ax_z.set_ylabel("z [mm]")
    ax_w.plot(t_ms, -1e3 * table[:, 2], label=label)
    ax_w.plot(t_ms, -1e3 * table[:, 4], "k--", lw=1, label="ODE, same drag law")
    ax_w.axhline(1e3 * v_terminal, color="grey", ls=":", lw=1, label=f"terminal {1e3 * v_terminal:.1f} mm/s")
    if band:
        ax_w.axhspan(1e3 * band[0], 1e3 * band[1], color="grey", alpha=0.2, label="tolerance")
    ax_w.set_xlabel("t [ms]")
    ax_w.set_ylabel("settling speed -w [mm/s]")
    for ax in (ax_z, ax_w):
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
