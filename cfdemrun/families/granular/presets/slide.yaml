# Dry granular slide (thesis 2.4.2; geometry of 4.4.3): a triangular mass, base 0.06 m and
# height 0.06 m, behind a gate on a 45 degree incline whose toe is 0.2 m from the back wall.
name: slide
geometry:
  kind: slide
  column_length: 0.06      # gate position = base of the triangle
  slope_angle_deg: 45
  slope_toe: 0.2
  tank_length: 0.7
  width: 0.0024
end_T: auto                # until the mass is at rest (rest), at most T = rest.max_T
rest:
  max_T: 20.0
outputs:
  profiles_T: [1, 2, 3]
  velocity_T: [1, 2, 3]
  forces_T: [1, 3]
material:
  # Rolling resistance: the coefficient chosen so that the deposit's flank angle matches the repose
  # angle of glass beads, 22-25 deg (shared/refdata/glass_bead_material_references.csv); without it
  # spheres roll on and the collapse runs out ~3 times too far. epsd, the spring and dashpot, since
  # Dec 24 (issue 40): cdt's constant torque chatters at rest by an amount that grows with the DEM
  # step, and under water its front crept on for longer the coarser the step (docs/physics.md).
  rolling_friction: 0.45
  rolling_model: epsd
