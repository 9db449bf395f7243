"""Gridded fields of a snapshot: velocity (yielded / static zones) and normal contact forces."""
from __future__ import annotations

import numpy as np
import pandas as pd


def _grid_index(x, z, cell):
    return np.floor(x / cell).astype(int), np.floor(z / cell).astype(int)


def velocity_grid(frame: dict, cell: float, static_speed: float) -> pd.DataFrame:
    """Mean velocity in square x-z cells (averaged over the width); 'yielded' where the
    mean speed exceeds static_speed."""
    ix, iz = _grid_index(frame["x"], frame["z"], cell)
    df = pd.DataFrame({"ix": ix, "iz": iz, "vx": frame["vx"], "vz": frame["vz"],
                       "speed": np.sqrt(frame["vx"] ** 2 + frame["vy"] ** 2 + frame["vz"] ** 2)})
    g = df.groupby(["ix", "iz"]).agg(n=("vx", "size"), vx=("vx", "mean"), vz=("vz", "mean"),
                                     speed=("speed", "mean")).reset_index()
    g["x"] = (g.pop("ix") + 0.5) * cell
    g["z"] = (g.pop("iz") + 0.5) * cell
    g["yielded"] = g["speed"] > static_speed
    return g[["x", "z", "n", "vx", "vz", "speed", "yielded"]]


def normal_forces(local: dict) -> pd.DataFrame:
    """Per-contact normal force magnitude at the contact point, from pair/gran/local
    columns (pos1, pos2, id1, id2, periodic flag, force, force_normal)."""
    c = [local[f"c_contacts[{k}]"] for k in range(1, 16)]
    x = 0.5 * (c[0] + c[3])
    z = 0.5 * (c[2] + c[5])
    fn = np.sqrt(c[12] ** 2 + c[13] ** 2 + c[14] ** 2)
    return pd.DataFrame({"x": x, "z": z, "fn": fn})


def force_depth_profile(contacts: pd.DataFrame, layers: int = 5) -> pd.DataFrame:
    """Mean normal force in horizontal layers from the bed up: largest at the bottom."""
    if contacts.empty:
        return pd.DataFrame(columns=["z_lo", "z_hi", "mean_fn", "contacts"])
    edges = np.linspace(0.0, contacts["z"].max() + 1e-12, layers + 1)
    k = np.clip(np.digitize(contacts["z"], edges) - 1, 0, layers - 1)
    g = contacts.groupby(k)["fn"].agg(["mean", "size"]).reindex(range(layers))
    return pd.DataFrame({"z_lo": edges[:-1], "z_hi": edges[1:], "mean_fn": g["mean"].values,
                         "contacts": g["size"].fillna(0).astype(int).values})
