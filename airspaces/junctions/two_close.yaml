# Two + junctions 80 m apart on one eastbound street W-A-B-E: northbound S1-A-N1 crosses at A, southbound N2-B-S2 at B.
name: two_close
defaults: {half_width: 20}
nodes:
  - {id: W, x: -300, y: 0}
  - {id: A, x: 0, y: 0}
  - {id: B, x: 80, y: 0}
  - {id: E, x: 380, y: 0}
  - {id: S1, x: 0, y: -300}
  - {id: N1, x: 0, y: 300}
  - {id: N2, x: 80, y: 300}
  - {id: S2, x: 80, y: -300}
tubes:
  - {id: WA, from: W, to: A}
  - {id: AB, from: A, to: B}
  - {id: BE, from: B, to: E}
  - {id: S1A, from: S1, to: A}
  - {id: AN1, from: A, to: N1}
  - {id: N2B, from: N2, to: B}
  - {id: BS2, from: B, to: S2}
