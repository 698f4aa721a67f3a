# The CARLA leaderboard agent (src/uad/carla/uad_agent.py): pass this file, or a checkpoint / run directory
# alone, as --agent-config. Fields and defaults: uad.carla.agent_config.CarlaAgentConfig; docs/carla.md.
ckpt_path: ???          # checkpoint file or run directory (its checkpoints/last.ckpt); relative to this file
rig: stp3               # conf/rig/<name>.yaml or a path (relative to this file): the cameras sensors() asks for
queue_length: 2         # frames per batch when the run directory has no config_resolved.yaml
plan_interval: 0.5      # s between plans (2 Hz); the controller runs every simulator tick on the held plan
lat_ref: 0.0            # the map's geo-reference in degrees (0, 0 for the leaderboard towns)
lon_ref: 0.0
gnss_gain: 0.05         # share of each GNSS fix taken per tick, the rest dead reckoning (speedometer + compass); 1 = raw GNSS
device: auto            # auto = cuda when available, else cpu
raw_log: null           # a folder: also record a raw log (docs/raw_logs.md) there, NNN/ per route (uad.carla.raw_log); relative to this file
raw_log_interval: 0.1   # s between recorded camera frames (10 Hz); poses and CAN every tick
vehicle:                # the ego car the controller steers (vehicle.lincoln.mkz2017)
  wheelbase: 2.85       # m
  max_steer: 1.2217     # rad: front-wheel angle at steer = 1 (70 degrees)
  rear_axle_offset: 2.725 # m from the rear axle forward to the planning-frame origin (the rig's LiDAR)
controller: {}          # uad.closed_loop.controller.ControllerConfig fields (defaults: the town's gains)
