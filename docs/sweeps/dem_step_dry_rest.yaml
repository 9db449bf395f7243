# The small dry collapse run on to T = 12 whatever the rest criterion says (it only reports it), in cdt
# and epsd at 0.2 and 0.1 Rayleigh times: the deposit's rms grain speed once at rest. docs/physics.md,
# "The DEM step and the rolling resistance". One rank per point:
#   cfdemrun sweep docs/sweeps/dem_step_dry_rest.yaml --out bench-results/dem-step-dry-rest --jobs 2
name: dem-step-dry-rest
base:
  preset: collapse
  geometry: {column_length: 0.03, column_height: 0.015, tank_length: 0.09}
  numerics: {settle_time: 0.12}
  outputs: {profiles_T: [0.0, 4.0], velocity_T: [2.0], forces_T: [2.0], vtk: false, plots: false}
  end_T: 12
grid:
  material.rolling_model: [cdt, epsd]
  numerics.rayleigh_fraction: [0.2, 0.1]
  numerics.seed: [5731, 1234, 98765]
