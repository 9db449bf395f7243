# The dry collapse's runout over the aspect ratio a = h0 / l0 (Lube et al. 2005: (L - l0) / l0 =
# 1.2 a below a = 1.8; lambda = runout / a within 1.2-1.9 in the quasi-2D laboratory series), the
# presets' contact (epsd 0.45) on a column 3 cm long, 1.5 to 6 cm high, two insertion seeds each.
# docs/physics.md, "The DEM step and the rolling resistance". One rank per point:
#   cfdemrun sweep docs/sweeps/aspect_ratio.yaml --out bench-results/aspect-ratio --jobs 2
name: aspect-ratio
base:
  preset: collapse
  geometry: {column_length: 0.03, tank_length: 0.15}
  outputs: {profiles_T: [0.0, 4.0], velocity_T: [2.0], forces_T: [2.0], vtk: false, plots: false}
zip:
  geometry.column_height: [0.015, 0.03, 0.045, 0.06]
  numerics.settle_time: [0.12, 0.16, 0.2, 0.24]
grid:
  numerics.seed: [5731, 1234]
