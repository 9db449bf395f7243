# Dry granular column collapse (thesis 2.4.1): glass beads, a = h0 / l0 = 0.5, gate up at 1 m/s.
# Friction set no. 1 of Table 2-2 (particle-wall 0.4, particle-gate 0.6), the thesis's best fit.
name: collapse
geometry:
  kind: collapse
  column_length: 0.0975
  column_height: 0.049
  tank_length: 0.2925      # 3 l0
  width: 0.0024            # periodic slab, 3 diameters
end_T: auto                # until the mass is at rest (rest), at most T = rest.max_T
rest:
  max_T: 20.0
outputs:
  profiles_T: [0, 2, 4]
  velocity_T: [1, 2, 3]
  forces_T: [2]
material:
  # Rolling resistance: the coefficient chosen so that the deposit's flank angle matches the repose
  # angle of glass beads, 22-25 deg (shared/refdata/glass_bead_material_references.csv); without it
  # spheres roll on and the collapse runs out ~3 times too far. epsd, the spring and dashpot, since
  # Dec 24 (issue 40): cdt's constant torque chatters at rest by an amount that grows with the DEM
  # step, and under water its front crept on for longer the coarser the step (docs/physics.md).
  rolling_friction: 0.45
  rolling_model: epsd
