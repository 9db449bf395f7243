# Rondon et al. (2011)'s loose and dense columns in a viscous liquid, as validate --full's loose_dense runs them
# (one seed here): the small column of free-rolling glass beads (sliding friction 0.4, no rolling resistance),
# settled loose (sliding friction 1 and the presets' rolling resistance 0.45 while settling: 0.535 in bulk) and
# dense (sliding friction 0.1: 0.604), in 20 mPa s (Stokes number 0.27) to T = 20 and the same pair dry:
# docs/physics.md, "Rondon's grains". One rank per point:
#   cfdemrun sweep docs/sweeps/loose_dense_rondon.yaml --out runs/loose-dense --jobs 2
name: loose-dense-rondon
base:
  preset: collapse_submerged
  geometry: {column_length: 0.03, column_height: 0.015, tank_length: 0.09}
  material: {rolling_friction: 0.0}
  numerics: {settle_time: 0.12, seed: 5731}
  outputs: {profiles_T: [0.0, 4.0], velocity_T: [], forces_T: [], vtk: false, plots: false}
  end_T: 20
zip:
  - numerics.settle_friction: [1.0, 0.1]
    numerics.settle_rolling_friction: [0.45, null]
  - fluid: [{tank_height: 0.04, water_depth: 0.025, water_viscosity: 0.02, coupling_interval: 5}, null]
    geometry.tank_length: [0.09, 0.15]
