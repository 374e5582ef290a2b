# A fork for re-routing in flight (README "Re-routing in flight", tests/test_routing_live.py):
# S -> A -> B, then B -> C -> D (40 m, the shortest) or B -> E -> D (41.6 m); E lies 3 m and
# more off BC where UAVs fly it (beyond r_a + r_s = 2.8 m of scenarios/reroute_fork.yaml).
# F -> C makes C a merge, so that BC's capacity is shared by two arms (20 m / 2.8 m / 2 = 3.6).
name: reroute_fork
defaults: {half_width: 1.0}
nodes:
  - {id: S, x: -30, y: 0}
  - {id: A, x: 0, y: 0}
  - {id: B, x: 20, y: 0}
  - {id: C, x: 40, y: 0}
  - {id: D, x: 60, y: 0}
  - {id: E, x: 30, y: 5}
  - {id: F, x: 40, y: -8}
tubes:
  - {id: SA, from: S, to: A}
  - {id: AB, from: A, to: B}
  - {id: BC, from: B, to: C}
  - {id: CD, from: C, to: D}
  - {id: BE, from: B, to: E}
  - {id: ED, from: E, to: D}
  - {id: FC, from: F, to: C}
