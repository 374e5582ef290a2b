# Geographic coordinates are converted to metres about the origin before any check.
# expect: tubes[1]:14: band of tube 'CD' crosses the band of tube 'AB' (line 13) but they share no node
origin: {lat: 52.0, lon: 5.0}
defaults: {half_width: 20}
nodes:
  # About 137 m west and east of the origin, and 111 m south and north of it.
  - {id: A, lat: 52.0, lon: 4.998}
  - {id: B, lat: 52.0, lon: 5.002}
  - {id: C, lat: 51.999, lon: 5.0}
  - {id: D, lat: 52.001, lon: 5.0}
tubes:
  # A west-east street and a south-north street crossing at the origin, with no node there.
  - {id: AB, from: A, to: B}
  - {id: CD, from: C, to: D}
