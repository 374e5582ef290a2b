# expect: YAML syntax error
airspace: ../../airspaces/single_tube.yaml
time_limit: 10
control: {r_s: 20, r_a: 30
vehicle: {l: 5, v_max: 10}
