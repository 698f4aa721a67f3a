"""A data-collection run: CARLA's autopilot drives, the rig is recorded as raw logs (docs/raw_logs.md).

`scripts/carla_collect.py` (conf/carla_collect.yaml, `CollectConfig`) connects to a CARLA 0.9.x
server, loads the town, sets synchronous mode at `fixed_delta` (20 Hz, as the leaderboard) and a
synchronous Traffic Manager, and per episode spawns the ego car on autopilot at the next spawn point
of a seeded order (`spawn_points`), background vehicles and walkers, and the agent's sensors on the
ego (`sensor_rig.rig_sensors`: the rig's cameras, IMU and GNSS with the leaderboard 1.0's settings and
noise). Each tick the readings become the leaderboard's sensor dict (`SensorQueue`; the speedometer
from the car's velocity) and go into the agent's `RawLogRecorder`: one numbered log per episode.

The pose is the simulator's (`ground_truth.ego_pose`), not the agent's GNSS / compass estimate: a
collection run may read the simulator, and the exact 6-DoF pose is the better training target.

Cleanup is in `finally` blocks, Ctrl-C included: a recorder is closed (its tables flushed: an
interrupted episode keeps what it recorded), every spawned actor destroyed, the world's settings and
the Traffic Manager's mode restored. This is the only module here that talks to a server; what it
calls is tested without one (tests/test_carla_collect.py). It has never run against a server.
"""

from __future__ import annotations

import json
import random
import time
from pathlib import Path

import carla

from uad.carla.collect_config import CollectConfig
from uad.carla.ground_truth import ego_pose, forward_speed
from uad.carla.raw_log import RawLogRecorder
from uad.carla.sensor_queue import SensorQueue, camera_array, gnss_array, imu_array
from uad.carla.sensor_rig import SPEED_ID, rig_sensors
from uad.carla.spawn_points import episode_spawns, spawn_order
from uad.data.rig import load_rig

# what the leaderboard 1.0 sets on its sensors, so that the recorded data looks like the agent's
SENSOR_ATTRIBUTES = {
    "sensor.camera.rgb": {
        "lens_circle_multiplier": 3.0,
        "lens_circle_falloff": 3.0,
        "chromatic_aberration_intensity": 0.5,
        "chromatic_aberration_offset": 0.0,
    },
    "sensor.other.imu": {
        "noise_accel_stddev_x": 0.001,
        "noise_accel_stddev_y": 0.001,
        "noise_accel_stddev_z": 0.015,
        "noise_gyro_stddev_x": 0.001,
        "noise_gyro_stddev_y": 0.001,
        "noise_gyro_stddev_z": 0.001,
    },
    "sensor.other.gnss": {"noise_alt_stddev": 5e-6, "noise_lat_stddev": 5e-6, "noise_lon_stddev": 5e-6},
}
SPAWN_TRIES = 10  # spawn points tried for the ego before an episode gives up
MANIFEST = "collect.jsonl"  # <out>/collect.jsonl: one line per log (town, spawn point, seed)


def connect(config: CollectConfig) -> carla.Client:
    """A client of a live server, or a ConnectionError naming host:port at once."""
    client = carla.Client(config.host, config.port)
    client.set_timeout(config.timeout)
    try:
        server = client.get_server_version()
    except RuntimeError as err:
        raise ConnectionError(
            f"CARLA collect: no CARLA server answered at {config.host}:{config.port} within "
            f"{config.timeout} s; start one ($CARLA_ROOT/CarlaUE4.sh -RenderOffScreen "
            f"-carla-rpc-port={config.port}) or set host= / port= ({err})"
        ) from err
    if server != client.get_client_version():
        print(
            f"warning: CARLA server {server}, client {client.get_client_version()}: install the server's client"
        )
    return client


def run_collection(config: CollectConfig) -> list[Path]:
    """Every episode's log folder. Each log is printed (and noted in <out>/collect.jsonl) as its
    episode ends, so an interrupt or an error leaves the list of what was written on the screen."""
    rig = load_rig(config.rig)
    client = connect(config)
    world = client.get_world()
    if not world.get_map().name.endswith(config.town):
        world = client.load_world(config.town)
    original = world.get_settings()
    traffic = client.get_trafficmanager(config.tm_port)
    written: list[Path] = []
    try:
        settings = world.get_settings()
        settings.synchronous_mode, settings.fixed_delta_seconds = True, config.fixed_delta
        settings.no_rendering_mode = False  # the cameras render
        world.apply_settings(settings)
        traffic.set_synchronous_mode(True)
        traffic.set_random_device_seed(config.seed)
        world.set_pedestrians_seed(config.seed)
        points = world.get_map().get_spawn_points()
        order = spawn_order(len(points), config.seed)
        for episode in range(config.episodes):
            written += run_episode(client, world, config, rig, points, order, episode)
    finally:
        traffic.set_synchronous_mode(False)
        world.apply_settings(original)
    return written


def run_episode(client, world, config, rig, points, order, episode: int) -> list[Path]:
    """Spawn, warm up, record `seconds`, and clean up whatever happens in between; [the log] or []."""
    rng = random.Random(config.seed * 100003 + episode)
    actors: list = []  # everything spawned, destroyed in reverse order
    recorder, spawn = None, None
    try:
        ego, start = spawn_ego(world, config, points, order, episode)
        actors.append(ego)
        spawn = order[start]
        ego.set_autopilot(True, config.tm_port)
        _, background = episode_spawns(order, start, config.vehicles)
        actors += spawn_vehicles(client, world, config, [points[i] for i in background], rng)
        actors += spawn_walkers(client, world, config, rng)
        specs = [s for s in rig_sensors(rig) if s["type"] != "sensor.speedometer"]
        queue = SensorQueue([s["id"] for s in specs], config.sensor_timeout)
        actors += [attach(world, ego, spec, queue) for spec in specs]
        frame = world.tick(config.timeout)
        # the spawn tick is always warm-up: a sensor may give nothing for the frame it was spawned in
        t0 = world.get_snapshot().timestamp.elapsed_seconds + max(config.warmup, config.fixed_delta)
        recorder = RawLogRecorder(config.out, rig, config.frame_interval)
        while True:
            snapshot = world.get_snapshot()
            if snapshot.frame != frame:
                raise RuntimeError(
                    f"CARLA collect: ticked frame {frame}, got the snapshot of {snapshot.frame}"
                )
            t = snapshot.timestamp.elapsed_seconds - t0  # s since recording started
            if t > config.seconds + 1e-6:
                break
            if t < -1e-6:
                queue.drop()  # warm-up: nothing is recorded, nothing piles up
            else:
                data = queue.gather(frame)
                car = snapshot.find(ego.id)
                transform = car.get_transform()
                data[SPEED_ID] = (frame, {"speed": forward_speed(car.get_velocity(), transform)})
                recorder.write_ego(data, max(t, 0.0), *ego_pose(transform))
            frame = world.tick(config.timeout)
    finally:
        try:
            logs = [] if recorder is None else close(recorder, config, episode, spawn)
        finally:  # the actors go even when the log cannot be written
            destroy(client, actors)
    return logs


def destroy(client, actors: list) -> None:
    """Stop the sensors and walker controllers, then destroy everything, newest first."""
    for actor in actors:
        if actor.type_id.startswith(("sensor.", "controller.ai.walker")):
            actor.stop()
    client.apply_batch_sync([carla.command.DestroyActor(a) for a in reversed(actors)], True)


def spawn_ego(world, config, points, order, episode: int):
    """The ego at the episode's spawn point, or the next free ones of the order; (actor, order index)."""
    blueprint = world.get_blueprint_library().find(config.vehicle)
    blueprint.set_attribute("role_name", "hero")
    for k in range(SPAWN_TRIES):
        index = (episode + k) % len(order)
        ego = world.try_spawn_actor(blueprint, points[order[index]])
        if ego is not None:
            return ego, index
    raise RuntimeError(f"CARLA collect: {config.vehicle} could not spawn at {SPAWN_TRIES} spawn points")


def spawn_vehicles(client, world, config, transforms, rng) -> list:
    """Background cars on autopilot, four-wheeled blueprints drawn with the episode's RNG."""
    library = [b for b in world.get_blueprint_library().filter("vehicle.*") if wheels(b) == 4]
    spawn, future = carla.command.SpawnActor, carla.command.FutureActor
    batch = [
        spawn(rng.choice(library), t).then(carla.command.SetAutopilot(future, True, config.tm_port))
        for t in transforms
    ]
    ids = [r.actor_id for r in client.apply_batch_sync(batch, True) if not r.error]
    return list(world.get_actors(ids))


def wheels(blueprint) -> int:
    return (
        blueprint.get_attribute("number_of_wheels").as_int()
        if blueprint.has_attribute("number_of_wheels")
        else 0
    )


def spawn_walkers(client, world, config, rng) -> list:
    """Pedestrians at random navigation points, each with an AI controller walking to another."""
    library = world.get_blueprint_library()
    walkers = list(library.filter("walker.pedestrian.*"))
    batch = []
    for _ in range(config.walkers):
        location = world.get_random_location_from_navigation()
        if location is not None:
            batch.append(carla.command.SpawnActor(rng.choice(walkers), carla.Transform(location)))
    bodies = [r.actor_id for r in client.apply_batch_sync(batch, True) if not r.error]
    controller = library.find("controller.ai.walker")
    batch = [carla.command.SpawnActor(controller, carla.Transform(), body) for body in bodies]
    brains = [r.actor_id for r in client.apply_batch_sync(batch, True) if not r.error]
    world.tick(config.timeout)  # controllers start on the next tick
    for brain in world.get_actors(brains):
        brain.start()
        brain.go_to_location(world.get_random_location_from_navigation())
        brain.set_max_speed(1.0 + rng.random())  # m/s, a walking pace
    return [*world.get_actors(bodies), *world.get_actors(brains)]  # destroyed in reverse: controllers first


def attach(world, ego, spec: dict, queue: SensorQueue):
    """One sensor of `rig_sensors` on the ego, its readings converted into the queue."""
    blueprint = world.get_blueprint_library().find(spec["type"])
    attributes = dict(SENSOR_ATTRIBUTES.get(spec["type"], {}))
    if spec["type"] == "sensor.camera.rgb":
        attributes.update(image_size_x=spec["width"], image_size_y=spec["height"], fov=spec["fov"])
    for key, value in attributes.items():
        blueprint.set_attribute(key, str(value))
    # sensor_tick stays 0: every sensor reads every tick, so every tick's dict is complete
    transform = carla.Transform(
        carla.Location(x=spec["x"], y=spec["y"], z=spec["z"]),
        carla.Rotation(pitch=spec["pitch"], yaw=spec["yaw"], roll=spec["roll"]),
    )
    sensor = world.spawn_actor(blueprint, transform, attach_to=ego)
    name = spec["id"]
    if spec["type"] == "sensor.camera.rgb":
        sensor.listen(lambda m: queue.put(name, m.frame, camera_array(m.raw_data, m.height, m.width)))
    elif spec["type"] == "sensor.other.imu":
        sensor.listen(lambda m: queue.put(name, m.frame, imu_array(m.accelerometer, m.gyroscope, m.compass)))
    else:
        sensor.listen(lambda m: queue.put(name, m.frame, gnss_array(m.latitude, m.longitude, m.altitude)))
    return sensor


def close(recorder: RawLogRecorder, config: CollectConfig, episode: int, spawn) -> list[Path]:
    """Flush the episode's log and say what it left (nothing when it ended before two recorded
    ticks); a log is noted in <out>/collect.jsonl with its town, spawn point and seed."""
    recorder.close()
    if not recorder.root.is_dir():
        print(f"episode {episode}: ended before two recorded ticks, no log")
        return []
    seconds = (recorder.stamps[-1] - recorder.stamps[0]) * 1e-6
    print(f"wrote {recorder.root} ({len(recorder.stamps)} ticks, {seconds:.2f} s)", flush=True)
    line = {"log": recorder.root.name, "town": config.town, "episode": episode, "spawn_point": spawn}
    line.update(
        seed=config.seed, vehicle=config.vehicle, rig=config.rig, time=time.strftime("%Y-%m-%dT%H:%M:%S")
    )
    with open(Path(config.out) / MANIFEST, "a") as f:
        f.write(json.dumps(line) + "\n")
    return [recorder.root]
