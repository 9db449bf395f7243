# A dry granular column collapsing into a layer of water (Robbe-Saule et al. 2021, Sarlin et al.
# 2021: the leading wave's A / h0 against the grains' front Froude number): the column stands dry
# behind the gate, the water fills the tank from the gate to the end wall, air above, coupled
# CFD-DEM (cfdemSolverVOF). Sweep the water depth (or the column height) to span Fr_f.
name: collapse_into_water
geometry:
  kind: collapse
  column_length: 0.05      # a = 2, as the papers' columns (aspect ratios 0.5-3)
  column_height: 0.1
  tank_length: 0.75        # the wave reaches the end wall after the run's end
  width: 0.006             # periodic DEM slab, 3 diameters = the mesh's one cell in y
material:
  # 2 mm glass beads: the papers found the grain size and density to matter little to the wave; against
  # the thesis's 0.8 mm beads a sixth as many grains in the slab and a DEM step 2.5 times as long
  diameter: 0.002
  youngs_modulus: 8.0e6    # the impact overlap of a grain falling the column's height within 5 % of d (4.9 %)
  rolling_friction: 0.45   # the dry collapse's calibration (deposit angle = repose angle of glass beads)
  rolling_model: epsd       # the dry presets' model (collapse.yaml says why)
numerics:
  settle_friction: 0.05    # settled dense, as the submerged collapse (solid fraction 0.63 here, 2 mm beads)
fluid:
  water_depth: 0.025
  water_x: [0.05, 0.75]    # from the gate, which holds the water until it rises, to the end wall
  tank_height: 0.12
  cell: 0.0025
  far_cell: 0.01           # beyond x = 0.37 m (the grains' reach and 2 depths past the last gauge) the cells grow to
                           # 1 cm: 9,264 cells for 14,400, the solver 0.82 times as long, A/h0 within its seeds' scatter
  averaging_length: 1.8    # grain diameters: 3.6 mm, the submerged collapse's kernel in metres
  coupling_interval: 14    # an exchange every 2.8e-4 s, one per CFD step (Courant 0.16 at free fall from the top)
  gauges_x: [0.22, 0.27, 0.32]   # 0.17-0.27 m ahead of the gate: beyond the grains' reach (0.13-0.15 m)
  gauge_every_T: 0.01
  write_every_T: 2.0
# The leading crest has passed the last gauge by T = 6 at every depth of `bench waves` (1.5-5 cm), and the
# wave has not yet reached the end wall, where its run-up climbs to the open top of the mesh and leaves
# (the water volume held to 5e-14 until T = 8.9 with 1.5 cm of water and lost 4e-5 by T = 9.5)
end_T: 7.0
outputs:
  runout_every_T: 0.05     # the front speed v_f: slopes over 0.5 T, 10 samples each
  profiles_T: [0, 1, 2, 4]
  velocity_T: [1, 2]
  forces_T: []
