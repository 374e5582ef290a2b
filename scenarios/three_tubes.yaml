# Flight experiment 2 of Quan et al. (2022), Section VI-B (docs/specification.md §7): the six UAVs of
# experiment 1 (v_m = 0.1 m/s for UAVs 1 and 2, 0.2 m/s for UAVs 3 to 6; r_s = 0.16 m,
# r_a = 0.4 m) fly the loop of three tubes clockwise, here two laps (six legs). The paper
# gives neither the tubes' geometry (ours: airspaces/three_tubes.yaml) nor the starts: they
# are drawn from `seed` anywhere in the room around the loop (within 0.6 m of a band,
# 0.5 m apart, clear of band edges by r_s), and each UAV begins its laps with the tube
# nearest to its start. Another seed is another fair trial (`utm sim ... --seed S`).
# Gains: the scale-aware defaults of ControlParams.for_scale (docs/specification.md §6: the paper's
# k = 1 makes this loop deadlock at laboratory scale).
name: three_tubes
description: Quan et al. (2022) flight experiment 2, six UAVs fly two clockwise laps of three tubes.
airspace: ../airspaces/three_tubes.yaml
seed: 1
period: 0.05
time_limit: 900
record_rate_hz: 4
control:
  r_s: 0.16
  r_a: 0.4
vehicle:
  l: 5
uavs:
  - count: 6
    start: {around_tubes: 0.6, min_spacing: 0.5, edge_clearance: 0.16}
    v_max: [0.1, 0.1, 0.2, 0.2, 0.2, 0.2]
    route: {loop: [AB, BC, CA], laps: 2}
