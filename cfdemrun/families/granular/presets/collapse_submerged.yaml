# Submerged granular column collapse (thesis 4.4.2): the dry collapse's beads under 0.07 m of
# water with air above, coupled CFD-DEM (cfdemSolverVOF). Thesis friction set: particle-particle
# 0.4, particle-wall 0.1 (its best fit: water lowers the wall friction), particle-gate 0.4.
name: collapse_submerged
geometry:
  kind: collapse
  column_length: 0.0975
  column_height: 0.048
  tank_length: 0.2925      # 3 l0 = 117 cells of 2.5 mm
  width: 0.0024            # periodic DEM slab, 3 diameters = the mesh's one cell in y
material:
  friction_wall: 0.1
  friction_gate: 0.4
  # the dry preset's calibration (deposit angle = repose angle of glass beads), same beads
  rolling_friction: 0.45
  rolling_model: epsd       # the dry presets' model (collapse.yaml says why)
numerics:
  # the thesis's bulk density 1536 kg/m3 is a solid fraction of 0.61: settled with friction
  # 0.05 (relaxed at the material's), against 0.58 with the material's friction
  settle_friction: 0.05
fluid:
  water_depth: 0.07
  tank_height: 0.1
  averaging_length: 4.5      # grain diameters, the kernel's standard deviation: on 2.5 mm cells the former
                            # one-cell smoothing; without any the packed bed is fluidised by cell-scale noise
  cell: 0.0025             # cell / particle = 3.125, 'divided' void fraction
  coupling_interval: auto  # 10 DEM steps in water, an exchange every 1e-4 s: the error budget puts 5 within its seeds' scatter (+4 % final
                           # runout); fewer in a viscous liquid, 5 at 20 mPa s (fluid_plan.coupling_interval)
  exchanges_per_cfd_step: auto  # 4 here: a CFD step of 4e-4 s, Courant 0.16 at the gate speed
end_T: auto                # until the mass is at rest (rest), at most T = rest.max_T
rest:
  max_T: 50.0              # wall friction 0.1: at rest from T = 17.9 in epsd (Dec 25); cdt crept on to T = 40.6
outputs:
  profiles_T: [0, 2, 5, 8]
  velocity_T: [2, 4, 6]
  forces_T: [2]
