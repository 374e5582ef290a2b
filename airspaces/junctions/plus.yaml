# A + junction: an eastbound street W -> C -> E crosses a northbound one S -> C -> N at C.
name: plus
defaults: {half_width: 20}
nodes:
  - {id: W, x: -300, y: 0}
  - {id: E, x: 300, y: 0}
  - {id: S, x: 0, y: -300}
  - {id: N, x: 0, y: 300}
  - {id: C, x: 0, y: 0}
tubes:
  - {id: WC, from: W, to: C}
  - {id: CE, from: C, to: E}
  - {id: SC, from: S, to: C}
  - {id: CN, from: C, to: N}
