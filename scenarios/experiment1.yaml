# Flight experiment 1 of Quan et al. (2022), Section VI-B (docs/specification.md §7): six UAVs pass the
# tube p_t1 = (1.4, 0) -> p_t2 = (-1.4, 0), r_t = 0.85 m; r_s = 0.16 m, r_a = 0.4 m;
# v_m = 0.1 m/s for UAVs 1 and 2 and 0.2 m/s for UAVs 3 to 6; at rest at the start; the
# paper's gains k1 = k2 = k3 = 1, eps = 1e-6, r_b = r_a, r_sr = r_rt = 1e4 m.
# Not given by the paper, so ours: the starts ("everywhere" in the room) drawn from `seed` in
# a 5 m x 4 m box around the tube, 0.5 m apart and clear of the band's edges by r_s; the
# autopilot gain l = 5 1/s of the paper's simulation.
name: experiment1
description: Quan et al. (2022) flight experiment 1, six UAVs pass one laboratory tube.
airspace: ../airspaces/experiment1.yaml
seed: 1
period: 0.05
time_limit: 600
record_rate_hz: 4
control:
  r_s: 0.16
  r_a: 0.4
  k1: 1
  k2: 1
  k3: 1
  eps_m: 1.0e-6
  eps_t: 1.0e-6
  eps_s: 1.0e-6
  r_b: 0.4
  r_sr: 1.0e4
  r_rt: 1.0e4
vehicle:
  l: 5
uavs:
  - count: 6
    start: {x: [-2.5, 2.5], y: [-2.0, 2.0], min_spacing: 0.5, edge_clearance: 0.16}
    v_max: [0.1, 0.1, 0.2, 0.2, 0.2, 0.2]
    route: [tube]
