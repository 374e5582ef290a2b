# Five arms at one node J, 72 degrees apart: three in (A, B, C), two out (D, F).
name: five_arm
defaults: {half_width: 20}
nodes:
  - {id: A, x: -350.0, y: 0.0}
  - {id: B, x: 283.156, y: -205.725}
  - {id: C, x: -108.156, y: 332.87}
  - {id: D, x: 283.156, y: 205.725}
  - {id: F, x: -108.156, y: -332.87}
  - {id: J, x: 0, y: 0}
tubes:
  - {id: AJ, from: A, to: J}
  - {id: BJ, from: B, to: J}
  - {id: CJ, from: C, to: J}
  - {id: JD, from: J, to: D}
  - {id: JF, from: J, to: F}
