"""The granular mass: which particles form it, where its front is, what its surface is."""
from __future__ import annotations

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

CONTACT_TOLERANCE = 0.1  # particles closer than d (1 + tol) count as touching


def connected_mass(xyz: np.ndarray, diameter: float, width: float) -> np.ndarray:
    """Boolean mask of the largest cluster of touching particles (periodic across the width).

    Scattered grains that lost contact with the mass are excluded, as in the thesis's
    runout definition.
    """
    if len(xyz) == 0:
        return np.zeros(0, bool)
    pts = np.array(xyz, dtype=float)
    pts[:, 1] = np.mod(pts[:, 1], width)
    lo = pts.min(axis=0)
    pts[:, [0, 2]] -= lo[[0, 2]]
    span = pts.max(axis=0)
    box = [2 * span[0] + 10 * diameter, width, 2 * span[2] + 10 * diameter]
    pts[:, 1] = np.minimum(pts[:, 1], np.nextafter(width, 0))
    tree = cKDTree(pts, boxsize=box)
    pairs = tree.query_pairs(diameter * (1 + CONTACT_TOLERANCE), output_type="ndarray")
    n = len(pts)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    return labels == np.bincount(labels).argmax()


def front_position(xyz: np.ndarray, diameter: float, width: float) -> float:
    """Leading edge (x + r) of the farthest particle still connected to the mass."""
    mask = connected_mass(xyz, diameter, width)
    return float(xyz[mask, 0].max() + diameter / 2)


def surface_profile(x: np.ndarray, z: np.ndarray, diameter: float, x_max: float, bin_width: float | None = None):
    """Top of the mass (z + r of the highest particle) in columns along x; NaN where empty."""
    bin_width = bin_width or diameter
    edges = np.arange(0.0, x_max + bin_width, bin_width)
    idx = np.clip(np.digitize(x, edges) - 1, 0, len(edges) - 2)
    top = np.full(len(edges) - 1, np.nan)
    np.fmax.at(top, idx, z + diameter / 2)
    return 0.5 * (edges[1:] + edges[:-1]), top


def deposit_angle(x_centres: np.ndarray, height: np.ndarray, base: np.ndarray | float = 0.0) -> float:
    """Slope angle [deg] of the deposit's flank: a line fitted where the height above the
    base lies between 10 % and 90 % of its maximum, beyond the highest point."""
    h = height - base
    ok = np.isfinite(h)
    if ok.sum() < 3:
        return float("nan")
    x_c, h = x_centres[ok], h[ok]
    peak = np.argmax(h)
    hmax = h[peak]
    sel = (h > 0.1 * hmax) & (h < 0.9 * hmax) & (np.arange(len(h)) > peak)
    if sel.sum() < 3:
        return float("nan")
    slope = np.polyfit(x_c[sel], h[sel], 1)[0]
    return float(np.degrees(np.arctan(abs(slope))))
