# Submerged granular slide (thesis 4.4.3): the dry slide's triangular mass on the 45 degree
# incline under 0.25 m of water in the 0.7 m x 0.3 m tank, coupled CFD-DEM (cfdemSolverVOF).
# Material as the submerged collapse (thesis): particle-wall 0.1, particle-gate 0.4.
name: slide_submerged
geometry:
  kind: slide
  column_length: 0.06      # gate position = base of the triangle (24 cells)
  slope_angle_deg: 45
  slope_toe: 0.2
  tank_length: 0.7         # 280 cells of 2.5 mm
  width: 0.0024
material:
  friction_wall: 0.1
  friction_gate: 0.4
  rolling_friction: 0.45
  rolling_model: epsd       # the dry presets' model (collapse.yaml says why)
numerics:
  # the thesis's bulk density 1536 kg/m3 (solid fraction 0.61), as the submerged collapse: settled
  # with friction 0.05 (relaxed at the material's); the pore water's feedback that made this dense
  # slide diverge at the release is gone with the void fraction filter (cfdemSolverVOF README)
  settle_friction: 0.05
fluid:
  water_depth: 0.25
  tank_height: 0.3
  averaging_length: 4.5      # grain diameters, the kernel's standard deviation: on 2.5 mm cells the former
                            # one-cell smoothing; without any the packed bed is fluidised by cell-scale noise
  cell: 0.0025
  # the pressure is half of this slide's time: its last solve to 1e-7 (the default 1e-8) takes the
  # solver 0.73 (submerged) / 0.81 (into water) of the time to T = 0.5 (bench pressure_solver's
  # GAMG rows, Dec 25; docs/physics.md, the pressure solve); the packed bed stays within issue 11's bound
  pressure_tolerance: 1.0e-7
  coupling_interval: auto  # 10 DEM steps in water, an exchange every 1e-4 s; fewer in a viscous liquid
  exchanges_per_cfd_step: auto  # 2 here: a CFD step of 2e-4 s, Courant 0.16 at sqrt(2 g h)
end_T: auto                # until the mass is at rest (rest), at most T = rest.max_T
rest:
  max_T: 30.0
outputs:
  profiles_T: [2, 3, 4, 5]
  velocity_T: [2, 4]
  forces_T: [2]
