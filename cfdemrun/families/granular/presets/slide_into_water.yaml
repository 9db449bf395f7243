# A dry granular slide running into water (Pilvar et al. 2019's transitional case): the dry slide's
# mass on the 45 degree incline, the still-water line 4 cm below its foot at the gate, air above,
# coupled CFD-DEM (cfdemSolverVOF). Gauges on the flat floor ahead of the incline's toe.
name: slide_into_water
geometry:
  kind: slide
  column_length: 0.06      # gate position = base of the triangle; its foot on the incline at z = 0.14 m
  slope_angle_deg: 45
  slope_toe: 0.2
  tank_length: 0.7
  width: 0.0024
material:
  friction_wall: 0.1       # the submerged slide's (the thesis's fit)
  friction_gate: 0.4
  rolling_friction: 0.45
  rolling_model: epsd       # the dry presets' model (collapse.yaml says why)
numerics:
  settle_friction: 0.05
fluid:
  water_depth: 0.1         # meets the incline at x = 0.1 m, 4 cm below the mass
  tank_height: 0.24
  cell: 0.0025
  # the pressure is half of this slide's time: its last solve to 1e-7 (the default 1e-8) takes the
  # solver 0.73 (submerged) / 0.81 (into water) of the time to T = 0.5 (bench pressure_solver's
  # GAMG rows, Dec 25; docs/physics.md, the pressure solve); the packed bed stays within issue 11's bound
  pressure_tolerance: 1.0e-7
  averaging_length: 4.5
  coupling_interval: auto  # 10 DEM steps in water; fewer in a viscous liquid
  gauges_x: [0.35, 0.45, 0.55]
  gauge_every_T: 0.01
  write_every_T: 2.0
# The leading crest has passed the last gauge (0.55 m) by T = 8; the wave (1 m/s in 10 cm of water)
# reaches the end wall, where its run-up would climb to the open top, after T = 9
end_T: 9.0
outputs:
  runout_every_T: 0.05
  profiles_T: [0, 2, 4]
  velocity_T: [2]
  forces_T: []
