# The small submerged collapse of the error budget (tests/small_scenes.py, seed 5731) at three wall frictions,
# under water and the same mass dry, each to rest, the gate's friction 0.4 throughout: docs/physics.md, "Wall
# friction under water and dry". One rank per point:
#   cfdemrun sweep docs/sweeps/wall_friction.yaml --out bench-results/wall-friction --jobs 2
name: wall-friction
base:
  preset: collapse_submerged
  geometry: {column_length: 0.03, column_height: 0.015, tank_length: 0.09}
  numerics: {settle_time: 0.12, seed: 5731}
  outputs: {profiles_T: [0.0, 4.0], velocity_T: [2.0], forces_T: [2.0], vtk: false, plots: false}
grid:
  material.friction_wall: [0.1, 0.2, 0.4]
  fluid: [{tank_height: 0.04, water_depth: 0.025}, null]
