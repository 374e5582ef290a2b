# A T junction whose two incoming tubes meet head-on: W -> J and E -> J, then J -> N.
name: t_head_on
defaults: {half_width: 20}
nodes:
  - {id: W, x: -400, y: 0}
  - {id: E, x: 400, y: 0}
  - {id: J, x: 0, y: 0}
  - {id: N, x: 0, y: 300}
tubes:
  - {id: WJ, from: W, to: J}
  - {id: EJ, from: E, to: J}
  - {id: JN, from: J, to: N}
