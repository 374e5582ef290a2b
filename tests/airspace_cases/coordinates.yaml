# expect: nodes[0]:9: lat/lon coordinates need a top-level 'origin' (lat, lon)
# expect: nodes[1]:10: give either x and y (m) or lat and lon (deg), not both
# expect: nodes[2]:11: missing required key 'y' (coordinates come in pairs)
# expect: nodes[3]:12: missing coordinates: give x and y (m) or lat and lon (deg)
# expect: nodes[4]:13: lat/lon coordinates need a top-level 'origin' (lat, lon)
# expect: nodes[4].lat:13: must be between -90 and 90 degrees, got 91
defaults: {half_width: 5}
nodes:
  - {id: A, lat: 48.1, lon: 11.5}
  - {id: B, x: 0, y: 0, lat: 48.1, lon: 11.5}
  - {id: C, x: 100}
  - {id: D}
  - {id: E, lat: 91, lon: 0}
tubes:
  - {id: AB, from: A, to: B}
  - {id: CD, from: C, to: D}
  - {id: EA, from: E, to: A}
