# expect: :10:13: uavs[1].start: start (520, 10) is in the band of its first tube 'tube' at or past its finishing line (x = 520 m along it, L = 500 m
# expect: against the paper's Assumption 2'
# A start in the band past the finishing line would "complete" at once (paper_40 had four).
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
control: {r_s: 20, r_a: 30}
vehicle: {l: 5, v_max: 10}
uavs:
  - {start: [-50, 0], route: [tube]}
  - {start: [520, 10], route: [tube]}
  - {start: [520, 200], route: [tube]}
