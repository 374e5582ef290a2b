# Calculation-speed comparison: the paper's law against an optimisation-based planner
# (paper Section VI-A-2 and Fig. "compare"; docs/specification.md §7). Format: docs/calc-speed.md.
# Run: utm calc-speed scenarios/calc_speed.yaml --out out/calc_speed
name: calc_speed
seed: 2022                 # every trial's start positions come from (seed, N, r_s, trial)
trials: 10                 # random initial configurations per setting (the paper: 10)
control_period: 0.1        # s, both methods
time_limit: 60             # s; a trial stops here if UAV 1 has not passed
n_uav: 10                  # baseline fleet size (the paper: 10)
initial_clearance: 0.5     # m; start positions are more than 2 r_s + this apart

tube:                      # one tube, width 2 r_t = 200 m
  start: [0, 0]            # p_t1 (UAV 1 starts here, at rest)
  end: [100, 0]            # p_t2, the finishing line passes through it
  half_width: 100          # r_t

radii:                     # the paper's values; r_s is also swept below
  r_s: 5
  r_a: 7.5
  r_d: 20

vehicle:                   # not given in the paper; docs/specification.md §7 (40-UAV run) uses l = 5
  v_max: 5                 # m/s, every UAV
  l: 5                     # 1/s, autopilot gain
  others_velocity: [1, 0]  # m/s, UAVs 2..N at the start

sweep:                     # as the paper's Fig. "compare"
  n_uav: [5, 10, 15, 20]   # at the baseline r_s
  r_s: [2, 3, 4, 5]        # m, at the baseline n_uav

planner:                   # the receding-horizon baseline (utm.planning)
  horizon: 10              # steps of control_period planned ahead (1 s)
  effort_weight: 0.1       # control effort against progress
  margin: 0.01             # m added to 2 r_s in the separation constraint
  max_iter: 100            # SLSQP iterations per solve
  couplings: [centralised, sequential]

quick:                     # utm calc-speed --quick: a small sweep for CI
  n_uav: [3, 6]            # at at_r_s (default: radii.r_s)
  r_s: [3, 5]              # m, at at_n_uav
  at_n_uav: 4
  trials: 1
