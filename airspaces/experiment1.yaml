# The tube of the paper's first flight experiment (Section VI-B; docs/specification.md §7):
# p_t1 = (1.4, 0), p_t2 = (-1.4, 0), r_t = 0.85 m, flown by six UAVs with r_s = 0.16 m,
# r_a = 0.4 m at v_m = 0.1 and 0.2 m/s. The speed limit is the fastest UAVs' v_m.
name: experiment1
description: The tube of flight experiment 1 of Quan et al. (2022), Section VI-B.
nodes:
  - {id: start, x: 1.4, y: 0}
  - {id: end, x: -1.4, y: 0}
tubes:
  - id: tube
    from: start
    to: end
    half_width: 0.85
    max_speed: 0.2
