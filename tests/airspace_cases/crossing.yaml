# expect: tubes[1]:15: band of tube 'CD' crosses the band of tube 'AB' (line 14) but they share no node
# A street that runs into another one (CD ends 2 m short of AB's centreline, inside its band)
# with no intersection node where they meet.
defaults: {half_width: 10}
nodes:
  - {id: A, x: 0, y: 0}
  - {id: B, x: 200, y: 0}
  - {id: C, x: 100, y: -100}
  - {id: D, x: 100, y: -2}
  # Parallel to AB, 20 m apart: the bands touch along an edge, which is allowed.
  - {id: E, x: 0, y: 20}
  - {id: F, x: 200, y: 20}
tubes:
  - {id: AB, from: A, to: B}
  - {id: CD, from: C, to: D}
  - {id: FE, from: F, to: E}
