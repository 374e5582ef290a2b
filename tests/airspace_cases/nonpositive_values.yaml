# expect: defaults.max_speed:5: must be greater than 0, got -1
# expect: tubes[0].half_width:11: must be greater than 0, got 0
# expect: tubes[1].half_width:12: must be greater than 0, got -3.5
defaults:
  max_speed: -1
nodes:
  - {id: A, x: 0, y: 0}
  - {id: B, x: 100, y: 0}
  - {id: C, x: 100, y: 100}
tubes:
  - {id: AB, from: A, to: B, half_width: 0}
  - {id: BC, from: B, to: C, half_width: -3.5}
