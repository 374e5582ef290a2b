# Six UAVs each way through the + junction of plus_airspace.yaml, in chains 20 m apart on the
# centrelines: the two streams meet at C and lock into a lattice (no UAV passes its finishing
# line again), a gridlock that would otherwise sit out the (huge) time limit. Checked with
# stall detection off (stall_window 1e12, time limit 1,500 s): nobody completes, and no UAV
# moves more than 7 cm between t = 100 s and t = 1,500 s.
name: plus_gridlock
airspace: plus_airspace.yaml
time_limit: 1.0e9
control: {r_s: 5, r_a: 10}
vehicle: {l: 5, v_max: 10}
uavs:
  - {start: [-290, 0], route: [WC, CE]}
  - {start: [-270, 0], route: [WC, CE]}
  - {start: [-250, 0], route: [WC, CE]}
  - {start: [-230, 0], route: [WC, CE]}
  - {start: [-210, 0], route: [WC, CE]}
  - {start: [-190, 0], route: [WC, CE]}
  - {start: [0, -290], route: [SC, CN]}
  - {start: [0, -270], route: [SC, CN]}
  - {start: [0, -250], route: [SC, CN]}
  - {start: [0, -230], route: [SC, CN]}
  - {start: [0, -210], route: [SC, CN]}
  - {start: [0, -190], route: [SC, CN]}
