# Re-routing in flight on a fork (README "Re-routing in flight"): u0 is planned S-A-B-C-D,
# the shortest way; four slow UAVs (0.2 m/s), 3 m apart, fly BC from the start and are still
# there when u0 reaches B. With `utm sim --reroute` or `utm run --reroute` u0 takes B-E-D.
# Fly it with the law alone (--no-junction-rule): the fork compiles into one junction cluster
# (a diverge just before a merge, docs/junctions.md), whose rule holds u0 at B while the slow
# UAVs are inside it, whichever way it takes.
name: reroute_fork
airspace: ../airspaces/reroute_fork.yaml
seed: 1
period: 0.05
time_limit: 240
control: {r_s: 0.3, r_a: 2.5}
vehicle: {l: 5}
uavs:
  - {name: b1, start: [26, 0], v_max: 0.2, route: [BC]}
  - {name: b2, start: [29, 0], v_max: 0.2, route: [BC]}
  - {name: b3, start: [32, 0], v_max: 0.2, route: [BC]}
  - {name: b4, start: [35, 0], v_max: 0.2, route: [BC]}
  - {name: u0, start: [-30, 0], v_max: 2.0, route: {origin: S, destination: D}}
