# An acute merge: two arms only 20 degrees apart (A, B) meet at J and leave east to E.
name: acute_merge
defaults: {half_width: 20}
nodes:
  - {id: A, x: -492.404, y: 86.824}
  - {id: B, x: -492.404, y: -86.824}
  - {id: J, x: 0, y: 0}
  - {id: E, x: 400, y: 0}
tubes:
  - {id: AJ, from: A, to: J}
  - {id: BJ, from: B, to: J}
  - {id: JE, from: J, to: E}
