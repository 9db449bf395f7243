"""Scene 3: the dam break of Lobovsky et al. (2014) on OpenFOAM interFoam (VOF), no DEM."""
