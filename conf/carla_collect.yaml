# CARLA's autopilot drives, the rig is recorded as raw logs (docs/carla.md#collecting-raw-logs-with-the-autopilot):
#   python scripts/carla_collect.py out=/data/carla_logs [town=Town05 episodes=10 seconds=60 rig=stp3 ...]
# Fields, defaults and checks: uad.carla.collect_config.CollectConfig. Needs a running CARLA 0.9.x server.
defaults:
  - override hydra/job_logging: none
  - override hydra/hydra_logging: none
  - _self_

out: ???                 # folder that receives one numbered log per episode (NNN/), a data.dataset.root
host: 127.0.0.1          # CARLA server
port: 2000               # its RPC port (it also uses port + 1)
timeout: 20.0            # s the client waits for the server (connect, load a town)
town: Town05             # map to load
tm_port: 8000            # Traffic Manager port
vehicle: vehicle.lincoln.mkz2017  # ego blueprint (the leaderboard 1.0 ego car)
rig: stp3                # conf/rig/<name>.yaml or a path: the cameras mounted on the ego
episodes: 1              # one log per episode, each from another spawn point
seconds: 60.0            # s of simulation recorded per episode
warmup: 2.0              # s driven before recording (the car settles, the Traffic Manager starts)
fixed_delta: 0.05        # s per synchronous tick (20 Hz, the leaderboard's)
frame_interval: 0.1      # s between recorded camera frames (10 Hz); poses and CAN every tick
vehicles: 30             # background vehicles on autopilot
walkers: 20              # background pedestrians
seed: 0                  # spawn points, blueprints, Traffic Manager, walkers
sensor_timeout: 10.0     # s a tick waits for every sensor's reading before it fails naming the silent ones

hydra:
  output_subdir: null    # no .hydra/ folder, no run directory: the logs under `out` are the output
  run:
    dir: .
  sweep:                 # -m (e.g. town=Town01,Town03): the jobs run one after another into the same `out`,
    dir: ${out}          # which also receives Hydra's multirun.yaml (the sweep's overrides)
    subdir: .
