# Closed-loop driving in the synthetic town (DESIGN.md §11; docs/closed_loop.md):
#   python scripts/closed_loop.py ckpt_path=<run dir or ckpt> [agent=uad|expert|<baseline>|all|[expert,uad]] [routes=default|smoke|long]
# Writes <run dir>/closed_loop/{summary.md, summary.json, <agent>/<route>.json, <agent>/<route>.gif}.
defaults:
  - _self_
  - paths: default
  - hydra: default
  - optional local: default

task_name: closed_loop
run_name: ${routes}
# a checkpoint file, a run directory, "last" (newest last.ckpt of logs/train/<train_run>) or null (no uad agent)
ckpt_path: null
train_run: "**"           # with ckpt_path=last: the training run_name to look in ("**" = any)
# agent(s): expert | uad | mean_trajectory | constant_velocity | ego_motion_mlp | ego_state_mlp, a list of them,
# or all (the expert, every baseline and, with a checkpoint, uad)
agent: all
routes: default           # a key of route_sets below
seed: null                # the learned baselines' fit and torch; null = the checkpoint's training seed (0 without one); the routes are fixed by route_sets
queue_length: 2           # frames per batch for a checkpoint whose run dir has no config_resolved.yaml
# inference settings of the uad agent's model over its checkpoint's (uad.checkpoint.INFERENCE_KEYS),
# e.g. +uad_model.ground_contact.stop_threshold=0.5 (the ground-contact stop, docs/closed_loop.md)
uad_model: {}
# the stop's creep (uad.closed_loop.stop_release.StopRelease): after standing hold_ticks planning ticks
# held by the stop, drive the plan without it for creep_ticks; null = the stop holds for as long as its
# contact lies on the path. e.g. 'uad_stop_release={hold_ticks: 20, creep_ticks: 4}'
uad_stop_release: null
# read the run's drive.yaml (its calibrated stop threshold and release, written after its fit:
# uad.closed_loop.drive_settings); the two settings above win where set. false: the checkpoint alone
drive_settings: true
animate: true             # one GIF per agent and route
workers: 1                # routes driven in parallel worker processes (the same results as 1)
animation:
  camera_size: [96, 168]  # front camera rendered for the GIF (H, W)
  fps: 4.0                # GIF frames per second (one frame per 0.5 s tick: 2x real time)
baselines_fit:            # planning inputs the non-visual baselines are fitted on (simulation only)
  split: train
  num_scenes: null        # null = the dataset default (48 train scenes)
  run: null               # null | checkpoint (the data the checkpoint's run trained on: recovery drives and rounds too) | a run dir
route_sets:               # uad.closed_loop.routes.RouteSetConfig; seeds 1001/2002/3003 (the data splits) are refused
  default:                # 10 routes of 250 m, each with a turn; about 2 min for UAD at experiment=synthetic size on 2 cores
    town_seed: 4004
    count: 10
    length: 250.0
  smoke:                  # 2 short routes, for tests and a quick look
    town_seed: 4004
    count: 2
    length: 90.0
  long:                   # 20 routes of 400 m on another town seed
    town_seed: 5005
    count: 20
    length: 400.0
  val:                    # where closed-loop recipes are chosen (default and long are reported, never tuned on)
    town_seed: 6006
    count: 10
    length: 250.0
  val_turns:              # the val town's first 10 routes with 3 turns or more (30 left/right turns): turns scored one by one
    town_seed: 6006
    count: 10
    length: 250.0
    min_turns: 3
sim:                      # uad.closed_loop.runner.ClosedLoopConfig
  plan_every: 5           # 10 Hz simulation steps per planning tick (2 Hz, as UAD)
  yield_time: 2.0         # s: a pedestrian waits at the kerb for an ego closer than this
  render_range: 100.0     # m: actors the cameras draw (as the data)
  command_lookahead: 10.0 # m: the route's next manoeuvre becomes the command this far ahead (92 % agreement)
  command_end_margin: 0.0 # m: ... until this far before the manoeuvre ends
  torch_threads: 1        # torch threads while an agent plans (0 = torch's default); see ClosedLoopConfig
  agent_status: step      # step (CAN bus: last 0.1 s) | interval (last 0.5 s) | no_accel (probe); see ClosedLoopConfig
  vehicle:                # uad.closed_loop.vehicle.VehicleConfig: kinematic bicycle
    wheelbase: 2.7        # m
    max_steer: 0.7        # rad at the front wheels for steer = +-1
    max_steer_rate: 2.0   # rad/s
    max_accel: 3.0        # m/s^2 at full throttle
    max_decel: 8.0        # m/s^2 at full brake
    max_speed: 20.0       # m/s
    rear_axle_offset: 0.94 # m from the rear axle to the planning origin (LiDAR)
  controller:             # uad.closed_loop.controller.ControllerConfig: pure pursuit + speed PID
    waypoint_dt: 0.5      # s between plan waypoints
    lookahead_min: 3.0    # m
    lookahead_gain: 0.6   # s (look-ahead = min + gain * speed)
    lookahead_max: 12.0   # m
    min_plan_length: 0.5  # m: a shorter plan keeps the wheel straight
    speed_horizon: 1.0    # s of plan that set the planned speed
    stop_speed: 0.3       # m/s: planned speed below this brakes fully
    kp: 0.6
    ki: 0.15
    kd: 0.02
    integral_limit: 3.0
    max_throttle: 0.8
    brake_gain: 0.6
    brake_deadband: 0.05
  score:                  # uad.closed_loop.monitor.ScoreConfig (penalties: uad.closed_loop.score.PENALTIES)
    blocked_time: 30.0    # s without progress end a route
    progress_step: 0.5    # m that count as progress
    timeout_per_metre: 0.4 # s per m of route (leaderboard 1.0)
    timeout_base: 10.0    # s
    max_deviation: 30.0   # m from the route end it
    far_share: 0.3        # ... and so does this share of the route driven over max_deviation / 2 away
    lane_tolerance: 0.5   # m past the road edge still in lane (CARLA)
    collision_memory: 5.0 # s before the same actor counts again (CARLA)
tags: []
