"""Coupled CFD-DEM runs with cfdemSolverVOF (LIGGGHTS inside OpenFOAM)."""
