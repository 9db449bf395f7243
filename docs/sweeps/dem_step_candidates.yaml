# cdt's step dependence on the small submerged collapse with more damping (restitution 0.5) and with a
# rougher floor (wall friction 0.4 against the preset's 0.1), run on to T = 24: does either carry it?
# docs/physics.md, "The DEM step". One rank per point:
#   cfdemrun sweep docs/sweeps/dem_step_candidates.yaml --out bench-results/dem-step-candidates --jobs 2
name: dem-step-candidates
base:
  preset: collapse_submerged
  geometry: {column_length: 0.03, column_height: 0.015, tank_length: 0.09}
  numerics: {settle_time: 0.12}
  fluid: {tank_height: 0.04, water_depth: 0.025}
  outputs: {profiles_T: [0.0, 4.0], velocity_T: [2.0], forces_T: [2.0], vtk: false, plots: false}
  end_T: 24
  material: {rolling_model: cdt}
grid:
  numerics.seed: [5731, 1234]
zip:
  - numerics.rayleigh_fraction: [0.2, 0.1]
    fluid.coupling_interval: [10, 20]
  - material.restitution: [0.5, 0.9]
    material.friction_wall: [0.1, 0.4]
