# The slab's width against the rolling resistance (issue 40 item 2): the small dry collapse to rest in
# the presets' contact (epsd 0.45), periodic across 3 diameters (the presets') and 6, three seeds each.
# docs/physics.md, "The DEM step and the rolling resistance". One rank per point:
#   cfdemrun sweep docs/sweeps/slab_width.yaml --out bench-results/slab-width --jobs 2
name: slab-width
base:
  preset: collapse
  geometry: {column_length: 0.03, column_height: 0.015, tank_length: 0.09}
  numerics: {settle_time: 0.12}
  outputs: {profiles_T: [0.0, 4.0], velocity_T: [2.0], forces_T: [2.0], vtk: false, plots: false}
grid:
  geometry.width: [0.0024, 0.0048]
  numerics.seed: [5731, 1234, 98765]
