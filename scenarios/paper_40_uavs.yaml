# The 40-UAV simulation of Quan et al. (2022), Section VI-A (docs/specification.md §7):
# r_s = 20 m, r_a = 30 m, r_d = 80 m, l_i = 5 1/s, v_m,i = 5 + i/4 m/s, all at rest;
# tube p_t1 = (0, 0) -> p_t2 = (500, 0), r_t = 150 m; eps = 1e-6, k1 = k2 = k3 = 1,
# r_b = r_a, r_sr = r_rt = 1e4 m. UAV 1 starts in conflict with the tube edge, UAVs 2 and 3
# in conflict with each other, as the paper sets them. The paper does not give the other 37
# starts ("everywhere"): they are drawn from `seed` in a box around the tube, at least
# 2 r_s + 10 m apart and clear of the band's edges by r_s, so that the only initial
# conflicts are the paper's three, and none in the band past the finishing line (x >= 500 m
# - eps_0, |y| <= 150 m), where a UAV would count as arrived before flying: the paper's
# Assumption 2' (before that rule, UAVs 13, 19, 20 and 25 were drawn there and "completed"
# at 0.05 s).
name: paper_40_uavs
description: Quan et al. (2022) Section VI-A, 40 UAVs pass one tube (other 37 starts seeded).
airspace: ../airspaces/single_tube.yaml
seed: 2022
period: 0.05
time_limit: 400
r_d: 80
record_rate_hz: 4
control:
  r_s: 20
  r_a: 30
  k1: 1
  k2: 1
  k3: 1
  eps_m: 1.0e-6
  eps_t: 1.0e-6
  eps_s: 1.0e-6
  r_b: 30
  r_sr: 1.0e4
  r_rt: 1.0e4
vehicle:
  l: 5
uavs:
  - {start: [0, 149.9], v_max: 5.25, route: [tube]}
  - {start: [-500, -0.1], v_max: 5.5, route: [tube]}
  - {start: [-500, 0.1], v_max: 5.75, route: [tube]}
  - count: 37
    start: {x: [-550, 650], y: [-420, 420], min_spacing: 50, edge_clearance: 20}
    v_max: [6.0, 6.25, 6.5, 6.75, 7.0, 7.25, 7.5, 7.75, 8.0, 8.25, 8.5, 8.75, 9.0, 9.25,
            9.5, 9.75, 10.0, 10.25, 10.5, 10.75, 11.0, 11.25, 11.5, 11.75, 12.0, 12.25, 12.5,
            12.75, 13.0, 13.25, 13.5, 13.75, 14.0, 14.25, 14.5, 14.75, 15.0]
    route: [tube]
