"""CARLA leaderboard 1.0 (DESIGN.md §11): a UAD checkpoint driving CARLA on the closed-loop parts.

`uad_agent` (the file the leaderboard loads by path; needs the `carla` client package), `base_agent`
(the stand-in for the leaderboard's base class when the leaderboard is not on the path),
`agent_config` (what `--agent-config` names), `sensor_rig` (a rig of conf/rig/, read by
`uad.data.rig`, as CARLA sensors and as `lidar2img`), `gnss` (GPS and compass -> the agent's world
frame), `global_plan` (RoadOption -> our command), `sensing` (the sensor dict -> the model batch),
`raw_log` (the sensors recorded as a raw log, docs/raw_logs.md, that `data=raw_log` reads). The planner is the closed-loop `UADAgent`
and the controller the closed-loop `TrajectoryController`: nothing here plans or controls anew.

The autopilot collection run (`scripts/carla_collect.py`): `collect` (the server loop), on
`collect_config` (its checked config), `sensor_queue` (sensor callbacks -> one tick's sensor dict),
`ground_truth` (the simulator's transform -> the raw log's pose) and `spawn_points` (seeded spawns).

Commands for a machine with CARLA: docs/carla.md. Only `uad_agent` and `collect` import `carla`;
the rest runs without it.
"""
