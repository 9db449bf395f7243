"""The initial packing of a granular scene: the solid fraction the mass settles to, asked for as
`numerics.packing`, reached by a preparation the plan names, and measured after settling.

The preparation is the sliding friction of every contact while the mass settles (then relaxed at
the material's before the release): frictionless grains pack densest, rough ones loosest. The
packing is measured in the mass's interior, `INSET_DIAMETERS` inside its walls, floor, gate and
top, where the size of the column does not set it: the bulk fraction, grains over the nominal
volume, carries the looser layers at the walls and is 0.02 lower on the small column than on the
full-size one at the same friction (docs/physics.md, initial packing).
"""
from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .scene import Scene

# (sliding friction while settling, interior solid fraction measured), densest first. Measured on
# the small column of the tests (3 x 1.5 cm, 2.2-2.5 k glass beads of 0.8 mm, rolling resistance
# epsd 0.45, wall friction 0.1, settled dry for 0.12 s and relaxed at the material's friction 0.4;
# interior 2 d in, sampled as below), the mean of four insertion seeds (5731, 1234, 4242, 98765;
# their sd 0.001-0.006, 0.002-0.003 on most rows; Dec 25). Beyond a friction of 0.6 the fill hardly
# loosens further (0.567 at 0.6, 0.560 at 1.0): that is the loosest this preparation gives, and a
# rolling resistance of 0.6-3 while settling at friction 1 gave no looser (0.552-0.562, one seed).
# The first calibration, in the rolling model cdt, read the same within 0.004 up to a friction of
# 0.6 and 0.5695 at 1.0.
CALIBRATION = ((0.0, 0.6551), (0.05, 0.6336), (0.1, 0.6212), (0.2, 0.6014), (0.3, 0.5895),
               (0.4, 0.5783), (0.6, 0.5671), (1.0, 0.5604))
CALIBRATED_ON = "the presets' 0.8 mm glass beads, rolling resistance epsd 0.45"
DENSEST = CALIBRATION[0][1]
LOOSEST = CALIBRATION[-1][1]
INSET_DIAMETERS = 2.0
SAMPLES = 200_000  # random points: a sampling error of 0.001 in the fraction


def settle_friction(scene: Scene) -> float | None:
    """The sliding friction the mass settles at: the one the calibration gives for the requested
    packing, else numerics.settle_friction (None: the material's own)."""
    target = scene.numerics.packing
    if target is None:
        return scene.numerics.settle_friction
    mu, phi = zip(*CALIBRATION)
    # the fraction falls as the friction rises; no finer than the calibration resolves
    return round(float(np.interp(target, phi[::-1], mu[::-1])), 3)


def preparation(scene: Scene) -> str:
    """The preparation in words, as the plan names it."""
    mu, rolling = settle_friction(scene), scene.numerics.settle_rolling_friction
    relaxed = "relaxed at the material's frictions before the release"
    if scene.numerics.packing is not None:
        return (f"settled at sliding friction {mu:.3f} for packing {scene.numerics.packing:g} (calibrated on "
                f"{CALIBRATED_ON}), {relaxed}")
    rolled = "" if rolling is None else f" and rolling resistance {rolling:g} (numerics.settle_rolling_friction)"
    if mu is None and rolling is None:
        return "settled at the material's frictions"
    sliding = "the material's sliding friction" if mu is None else f"sliding friction {mu:g} (numerics.settle_friction)"
    return f"settled at {sliding}{rolled}, {relaxed}"


def interior_fraction(scene: Scene, x: np.ndarray, y: np.ndarray, z: np.ndarray, top: float) -> float:
    """Solid fraction of the settled mass in its interior: the share of random points, INSET_DIAMETERS
    inside the back wall, the gate, the floor (or incline) and the top, that lie in a grain (the
    slab is periodic across its width). NaN if the mass is too small to have an interior."""
    from scipy.spatial import cKDTree

    from .shape import floor_height

    d, w, l0 = scene.material.diameter, scene.geometry.width, scene.geometry.column_length
    inset = INSET_DIAMETERS * d
    rng = np.random.default_rng(0)
    px = rng.uniform(inset, l0 - inset, SAMPLES)
    pz = rng.uniform(0.0, top - inset, SAMPLES)
    inside = pz >= floor_height(scene, px) + inset
    if inside.sum() < SAMPLES // 100:
        return float("nan")
    points = np.column_stack([px[inside], rng.uniform(0.0, w, inside.sum()), pz[inside]])
    centres = np.column_stack([x, np.mod(y, w), z])
    images = np.concatenate([centres + [0.0, k * w, 0.0] for k in (-1, 0, 1)])
    distance, _ = cKDTree(images).query(points)
    return float(np.mean(distance < d / 2))


def problems(scene: Scene) -> list[str]:
    """A packing the preparation cannot reach, or asked for twice."""
    num = scene.numerics
    found = []
    if num.packing is not None and num.settle_friction is not None:
        found.append("numerics.packing: set either packing or settle_friction (its preparation), not both "
                     "(--set numerics.settle_friction=null)")
    if num.packing is not None and num.settle_rolling_friction is not None:
        found.append("numerics.settle_rolling_friction: the packing's calibration settles at the material's rolling "
                     "resistance; with a rolling resistance of its own set settle_friction, not packing "
                     "(--set numerics.packing=null)")
    if num.packing is not None and not LOOSEST <= num.packing <= DENSEST:
        found.append(f"numerics.packing: {num.packing:g} is beyond what settling reaches with these beads: "
                     f"{LOOSEST:.4f} to {DENSEST:.4f} in the interior (sliding friction {CALIBRATION[-1][0]:g} "
                     f"to {CALIBRATION[0][0]:g} while settling)")
    return found
