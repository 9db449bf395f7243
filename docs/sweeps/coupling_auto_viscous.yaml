# The small submerged collapse (tests/small_scenes.py, the presets' dense packing) at 20 mPa s to T = 8:
# the exchange that 'auto' chooses (fluid.coupling_interval: auto, one exchange per CFD step) against the
# 10 DEM steps of water and against 2 DEM steps (a CFD step of 2e-5 s, the finest of the CFD-step table),
# at two insertion seeds: docs/physics.md, the viscous regime. One rank per point:
#   cfdemrun sweep docs/sweeps/coupling_auto_viscous.yaml --out bench-results/coupling-auto --jobs 2
name: coupling-auto-viscous
base:
  preset: collapse_submerged
  geometry: {column_length: 0.03, column_height: 0.015, tank_length: 0.09}
  numerics: {settle_time: 0.12}
  fluid: {tank_height: 0.04, water_depth: 0.025, water_viscosity: 0.02}
  outputs: {profiles_T: [0.0, 4.0], velocity_T: [2.0], forces_T: [2.0], vtk: false, plots: false}
  end_T: 8
zip:
  fluid.coupling_interval:       [auto, auto, 10,   10,   2,    2]
  fluid.exchanges_per_cfd_step:  [auto, auto, auto, auto, 1,    1]
  numerics.seed:                 [5731, 1234, 5731, 1234, 5731, 1234]
