# A granular slide into still water inside the range of the impulse product laws (Heller 2007, Heller &
# Hager 2010: shared/refdata/impulse_wave_laws.csv), the third slide of `cfdemrun bench impulse_slides`, in
# the middle of its P: a 2 cm triangle of the thesis's 0.8 mm glass beads on its 45 degree incline, the
# mass's foot 2.5 cm above 2.5 cm of still water, dry above it, air over all; coupled CFD-DEM
# (cfdemSolverVOF). slide_into_water (Pilvar et al.'s transitional slide) enters at F 0.66, below the
# laws' F >= 0.86: this one drops as far as the water is deep before it and enters at F 1.13 (P 0.51).
name: slide_impulse
geometry:
  kind: slide
  column_length: 0.02      # gate position = base of the triangle; its foot on the incline at z = 0.05 m
  slope_angle_deg: 45
  slope_toe: 0.07
  tank_length: 0.52        # 17 depths beyond the still-water line and 5 cm more: the reflection of the leading
                           # wave from the end wall comes back to the last gauge after its crest has passed
  width: 0.0024
material:
  friction_wall: 0.1       # the slide presets' (slide_into_water.yaml)
  friction_gate: 0.4
  rolling_friction: 0.45
  rolling_model: epsd
numerics:
  settle_friction: 0.05
  settle_time: 0.12
fluid:
  water_depth: 0.025       # meets the incline at x = 0.045 m
  tank_height: 0.08        # 1 cm over the mass's top
  cell: 0.0025             # 10 cells per depth, 3 per crest: 2 minutes on 1 core; cells of 1.25 mm (the bench's
                           # checks) raise the crest by 19 % and take 3-4 times as long
  pressure_tolerance: 1.0e-7
  averaging_length: 4.5
  coupling_interval: auto  # 10 DEM steps in water; fewer in a viscous liquid
  # x / h = 2, 3, 4.5, 6, 8, 10, 12.5 and 15 from the still-water line: the law's x_M (5.5 P^0.5 h) among them
  gauges_x: [0.095, 0.12, 0.1575, 0.195, 0.245, 0.295, 0.3575, 0.42]
  gauge_every_T: 0.01
  write_every_T: 5.0
# 0.1 s to the impact and 21 sqrt(h / g) more: the leading crest has passed the gauge at 15 h
end_T: 26.0
outputs:
  runout_every_T: 0.05
  profiles_T: [0, 4]
  velocity_T: []
  forces_T: []
