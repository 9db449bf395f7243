# The small submerged collapse run on to T = 30 whatever the rest criterion says (it only reports it): does the
# front stop where the criterion fires? cdt at 0.2 and 0.1 Rayleigh times (seed 5731), epsd (seeds 98765, 5731).
# docs/physics.md, "The DEM step". One rank per point:
#   cfdemrun sweep docs/sweeps/dem_step_creep.yaml --out bench-results/dem-step-creep --jobs 2
name: dem-step-creep
base:
  preset: collapse_submerged
  geometry: {column_length: 0.03, column_height: 0.015, tank_length: 0.09}
  numerics: {settle_time: 0.12}
  fluid: {tank_height: 0.04, water_depth: 0.025}
  outputs: {profiles_T: [0.0, 4.0], velocity_T: [2.0], forces_T: [2.0], vtk: false, plots: false}
  end_T: 30
zip:
  material.rolling_model: [cdt, cdt, epsd, epsd]
  numerics.seed: [5731, 5731, 98765, 5731]
  numerics.rayleigh_fraction: [0.2, 0.1, 0.2, 0.1]
  fluid.coupling_interval: [10, 20, 10, 20]

