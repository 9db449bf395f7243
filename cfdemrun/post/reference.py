"""Published reference numbers from shared/refdata (scaling laws), with their sources."""
from __future__ import annotations

# Lube et al. (2005), quasi-2D channel, a below ~1.8: (L_inf - l0) / l0 = 1.2 a, and
# H_inf = h0 for a below ~1.15 (granular_collapse_scaling_laws.csv). Another quote of the
# same paper gives 1.6 a; Lajeunesse et al. (2005) give 1.8 a for glass beads.
LUBE_RUNOUT_COEFF = 1.2
RUNOUT_COEFF_RANGE = (1.2, 1.8)


def collapse_runout(aspect: float) -> float:
    return LUBE_RUNOUT_COEFF * aspect if aspect < 1.8 else 1.9 * aspect ** (2 / 3)


def collapse_final_height_ratio(aspect: float) -> float:
    """H_inf / h0 (Lube 2005)."""
    return 1.0 if aspect < 1.15 else aspect ** 0.4 / aspect


# The thesis's regime boundaries (end of the acceleration, start of the deceleration) in T, read off
# its runout curves: dry collapse 2.4.1, dry slide 2.4.2, submerged collapse 4.4.2 (none given for
# the submerged slide). Keyed by (geometry kind, submerged).
THESIS_REGIMES_T = {("collapse", False): (1.0, 3.0), ("slide", False): (1.5, 3.5), ("collapse", True): (0.1, 8.0)}
