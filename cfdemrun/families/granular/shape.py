"""The scene's solid shapes as functions of the Scene alone: incline, floor, closed gate. The
plan, the meshes, the fluid case and the report all ask here."""
from __future__ import annotations

import math

import numpy as np

from .scene import Scene


def incline_height(scene: Scene, x: float) -> float:
    g = scene.geometry
    return scene.slide_top - x * math.tan(math.radians(g.slope_angle_deg))


def floor_height(scene: Scene, x: np.ndarray) -> np.ndarray:
    """Height of the floor under x: 0 for a collapse, the incline (never below 0) for a slide."""
    if scene.geometry.kind == "collapse":
        return np.zeros_like(x)
    return np.maximum(incline_height(scene, x), 0.0)


def gate_span(scene: Scene) -> tuple[float, float]:
    """Lower and upper edge of the closed gate: from the floor (or incline) to 2 d above the mass."""
    g, d = scene.geometry, scene.material.diameter
    if g.kind == "collapse":
        return 1e-6, g.column_height + 2 * d
    return incline_height(scene, g.column_length) + 1e-6, scene.slide_top + 2 * d
