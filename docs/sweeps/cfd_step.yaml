# The small submerged collapse (tests/small_scenes.py) to T = 10 with a CFD step and an exchange from one
# DEM step (1e-5 s) to the presets' 4e-4 s, in the face and the cell form, the face form also without the
# void fraction filter and without the smoothing: docs/physics.md, "the CFD step". One rank per point:
#   cfdemrun sweep docs/sweeps/cfd_step.yaml --out bench-results/cfd-step --jobs 2
# The budget (cfdemrun bench error_budget collapse_submerged) holds the rest of the ladder.
name: cfd-step
base:
  preset: collapse_submerged
  geometry: {column_length: 0.03, column_height: 0.015, tank_length: 0.09}
  numerics: {settle_time: 0.12}
  fluid: {tank_height: 0.04, water_depth: 0.025}
  outputs: {profiles_T: [0.0, 4.0], velocity_T: [2.0], forces_T: [2.0], vtk: false, plots: false}
  end_T: 10
zip:
  fluid.coupling_interval:              [2,    1,    10,   5,     10,    10,    10,    2,    10,   2,    2]
  fluid.exchanges_per_cfd_step:         [1,    1,    1,    1,     8,     1,     4,     1,    1,    1,    1]
  fluid.face_drag:                      [true, true, false, false, false, true, false, true, true, true, false]
  fluid.void_fraction_relaxation_time:  [null, null, null, null,  null,  null,  null,  0,    0,    null, null]
  fluid.averaging_length:               [4.5,  4.5,  4.5,  4.5,   4.5,   4.5,   4.5,   4.5,  4.5,  0,    4.5]
  numerics.seed:                        [5731, 5731, 5731, 5731,  5731,  1234,  5731,  5731, 5731, 5731, 5731]
