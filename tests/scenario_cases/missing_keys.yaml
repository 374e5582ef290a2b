# expect: :3:1: missing required key 'control'
# expect: :3:1: missing required key 'uavs'
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
vehicle: {l: 5, v_max: 10}
