# A Y junction: two arms 60 degrees apart (A, B) merge at J and leave east to E.
name: y_merge
defaults: {half_width: 20}
nodes:
  - {id: A, x: -346.41, y: 200.0}
  - {id: B, x: -346.41, y: -200.0}
  - {id: J, x: 0, y: 0}
  - {id: E, x: 400, y: 0}
tubes:
  - {id: AJ, from: A, to: J}
  - {id: BJ, from: B, to: J}
  - {id: JE, from: J, to: E}
