# The tube of the paper's 40-UAV simulation (Section VI-A; docs/specification.md §7):
# p_t1 = (0, 0), p_t2 = (500, 0), r_t = 150 m. The paper sets no speed limit in the tube
# (each UAV has its own v_m,i = 5 + i/4 m/s), so none is given here.
name: single_tube
description: The 40-UAV simulation tube of Quan et al. (2022), Section VI-A.
nodes:
  - {id: start, x: 0, y: 0}
  - {id: end, x: 500, y: 0}
tubes:
  - id: tube
    from: start
    to: end
    half_width: 150
