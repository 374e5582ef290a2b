# Two one-way tubes that meet head-on at node C: west -> C and east -> C, on one line.
# A gridlock by construction (tests/test_sim_end.py): a UAV on each tube flies towards C on
# the centreline, the avoidance barrier stops the pair about 2 r_s apart, short of both
# finishing lines, and nothing in the law moves either sideways.
name: head_on
nodes:
  - {id: W, x: 0, y: 0}
  - {id: C, x: 200, y: 0}
  - {id: E, x: 400, y: 0}
tubes:
  - {id: WC, from: W, to: C, half_width: 30}
  - {id: EC, from: E, to: C, half_width: 30}
