# A U-turn between the two one-way halves of a street 50 m apart: eastbound W1-X1-E1 (y = 25), westbound E2-X2-W2 (y = -25), U-turners X1 -> X2 merge with the westbound traffic at X2.
name: u_turn
defaults: {half_width: 12}
nodes:
  - {id: W1, x: -400, y: 25}
  - {id: X1, x: 0, y: 25}
  - {id: E1, x: 300, y: 25}
  - {id: E2, x: 300, y: -25}
  - {id: X2, x: 0, y: -25}
  - {id: W2, x: -400, y: -25}
tubes:
  - {id: W1X1, from: W1, to: X1}
  - {id: X1E1, from: X1, to: E1}
  - {id: E2X2, from: E2, to: X2}
  - {id: X2W2, from: X2, to: W2}
  - {id: X1X2, from: X1, to: X2}
