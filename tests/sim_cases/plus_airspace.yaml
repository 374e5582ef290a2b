# A + junction: an eastbound street W -> C -> E crossing a northbound one S -> C -> N at C.
name: plus
nodes:
  - {id: W, x: -300, y: 0}
  - {id: E, x: 300, y: 0}
  - {id: S, x: 0, y: -300}
  - {id: N, x: 0, y: 300}
  - {id: C, x: 0, y: 0}
tubes:
  - {id: WC, from: W, to: C, half_width: 20}
  - {id: CE, from: C, to: E, half_width: 20}
  - {id: SC, from: S, to: C, half_width: 20}
  - {id: CN, from: C, to: N, half_width: 20}
