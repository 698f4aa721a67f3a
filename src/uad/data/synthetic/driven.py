"""Driven samples: closed-loop drives of the town replayed as training scenes (DESIGN.md §11).

A drive round is a small versioned JSON file (`save_round` / `load_round`): which policy drove, which
teacher labelled, on which routes, and per episode the key of the drive (`closed_loop.recording`):
town (seed, index, variation), the ego's pose and speed after every 10 Hz step, and per planning tick
the teacher's plan, the route command and the ego status the agent was handed. No pixels.

`replay(episode)` rebuilds the drive: the same `TownWorld`, the same warm-up, then the recorded ego
pose set after every step, so every actor does exactly what it did in the drive. Every planning tick
(every `plan_every` steps, warm-up included, which gives the first tick its history frame) becomes a
keyframe of a `DrivenScene`, a `Scene` whose label, command and ego status come from the recording
instead of from its own future. The dataset renders it with the same renderer, labeler and cache as
every clean sample (`SyntheticTownDataset(driven=...)`).
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from uad.data.batch import EGO_STATUS_FIELDS, NUM_FUTURE_STEPS
from uad.data.synthetic.map import road_polygons
from uad.data.synthetic.simulation import Scene

ROUND_VERSION = 1
KINDS = ("recovery", "aggregation")


@dataclass
class DrivenScene(Scene):
    plans: np.ndarray = None  # [K, T, 2] the teacher's plan at each keyframe (NaN where none)
    commands: np.ndarray = None  # [K] route command (-1 where none)
    statuses: np.ndarray = None  # [K, E] ego status the agent was handed
    sample_keyframes: np.ndarray = None  # keyframes that are samples (the ticks after the take-over)

    def label(self, k: int) -> tuple[torch.Tensor, torch.Tensor]:
        """The teacher's plan [T, 2] at keyframe k and its mask (every step valid)."""
        plan = torch.from_numpy(self.plans[k]).float()
        return plan, torch.ones(len(plan))


def episode_key(episode: dict) -> str:
    """A short content hash of an episode: the cache token of its samples (a re-recorded drive that
    differs gets new tokens, never stale pixels)."""
    keys = ("seed", "index", "variation", "crossers", "poses", "ticks")  # no "crossers": as in earlier rounds
    text = json.dumps({k: episode[k] for k in keys if k in episode})
    return hashlib.sha1(text.encode()).hexdigest()[:12]


def save_round(path, kind: str, episodes: list[dict], provenance: dict) -> Path:
    """Write a round atomically (json floats round-trip exactly, so a replay is bit-exact)."""
    if kind not in KINDS:
        raise ValueError(f"drive round: kind must be one of {list(KINDS)}, got {kind!r}")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    data = {"version": ROUND_VERSION, "kind": kind, "provenance": provenance, "episodes": episodes}
    tmp = path.with_suffix(f".tmp{os.getpid()}")
    tmp.write_text(json.dumps(data))
    os.replace(tmp, path)
    return path


def load_round(path) -> dict:
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"drive round: {path} does not exist (data.dataset.driven lists it)")
    try:
        data = json.loads(path.read_text())
    except json.JSONDecodeError as err:
        raise ValueError(f"drive round: {path} is not valid JSON ({err})") from err
    if data.get("version") != ROUND_VERSION:
        raise ValueError(
            f"drive round: {path} has version {data.get('version')!r}, this code reads {ROUND_VERSION}"
        )
    for i, ep in enumerate(data.get("episodes", [])):
        missing = [k for k in ("seed", "index", "variation", "poses", "ticks", "warmup_steps") if k not in ep]
        if missing:
            raise KeyError(f"drive round: {path} episode {i} lacks {missing}")
    return data


def replay(episode: dict) -> DrivenScene:
    """The recorded drive as a scene whose keyframes are its planning ticks (see the module doc)."""
    from uad.closed_loop.observation import ego_status
    from uad.closed_loop.world import TownWorld

    world = TownWorld(
        episode["seed"],
        episode["index"],
        episode["variation"],
        episode["yield_time"],
        crossers=int(episode.get("crossers", 0)),
    )
    every, warm = int(episode["plan_every"]), int(episode["warmup_steps"])
    if warm % every:
        raise ValueError(f"driven episode {episode.get('name')}: warm-up {warm} is not a multiple of {every}")
    frames = []

    def capture():
        xy, yaw, _ = world.actor_state()
        status = ego_status(world.ego_speed, world.ego_accel, world.ego_yaw_rate)
        frames.append((xy, yaw, world.ego_pose, status, world.tracker.s))

    capture()
    for i in range(warm):
        world.step_as_expert()
        if (i + 1) % every == 0:
            capture()
    for i, (x, y, yaw, speed) in enumerate(episode["poses"]):
        world.step()
        world.set_ego((x, y, yaw), speed)
        if (warm + i + 1) % every == 0:
            capture()
    k = len(frames)
    plans = np.full((k, NUM_FUTURE_STEPS, 2), np.nan)
    commands = np.full(k, -1, dtype=np.int64)
    statuses = np.stack([f[3] for f in frames])
    samples = []
    for tick in episode["ticks"]:
        frame = (warm + int(tick["step"])) // every  # the world before the tick's step
        if frame >= k:
            raise ValueError(f"driven episode {episode.get('name')}: tick at step {tick['step']} has no pose")
        plans[frame] = np.asarray(tick["label"], np.float64)[:NUM_FUTURE_STEPS]
        commands[frame], statuses[frame] = int(tick["command"]), np.asarray(tick["status"], np.float64)
        samples.append(frame)
    poses = np.array([f[2] for f in frames])
    return DrivenScene(
        name=episode.get("name", f"driven-{episode['seed']}-{episode['index']}"),
        network=world.network,
        raster=world.raster,
        road_polygons=road_polygons(world.network),
        buildings=world.buildings,
        building_colours=world.building_colours,
        route=world.route,
        labels=world.labels,
        sizes=world.sizes,
        colours=world.colours,
        actor_xy=np.stack([f[0] for f in frames]),
        actor_yaw=np.stack([f[1] for f in frames]),
        ego_xy=poses[:, :2],
        ego_yaw=poses[:, 2],
        ego_status={f: statuses[:, i] for i, f in enumerate(EGO_STATUS_FIELDS)},
        ego_reason=np.zeros(k, dtype=np.int64),
        ego_braking=np.zeros(k, dtype=bool),
        keyframe_steps=np.arange(k),
        plans=plans,
        commands=commands,
        statuses=statuses,
        sample_keyframes=np.array(samples, dtype=np.int64),
        route_s=np.array([f[4] for f in frames]),
    )


def sample_index(rounds: list[dict]) -> list[tuple[int, int, int]]:
    """(round, episode, tick) of every labelled tick, in file order: the driven part of a split."""
    return [
        (r, e, t)
        for r, data in enumerate(rounds)
        for e, ep in enumerate(data["episodes"])
        for t in range(len(ep["ticks"]))
    ]


def lane_offsets(scene: Scene, keyframes) -> tuple[np.ndarray, np.ndarray]:
    """Lateral offset (m, > 0 left) of the ego from its route's lane centre and heading error (rad)
    at the given keyframes of a scene, clean or driven (a clean scene's ego is on it: both 0)."""
    path = scene.route.path
    keyframes = np.asarray(keyframes, dtype=np.int64)
    xy = scene.ego_xy[scene.keyframe_steps[keyframes]]
    yaw = scene.ego_yaw[scene.keyframe_steps[keyframes]]
    i = np.argmin(((xy[:, None] - path.points[None]) ** 2).sum(-1), axis=1)  # (K,) nearest path point
    rel, h = xy - path.points[i], path.heading[i]
    lateral = -rel[:, 0] * np.sin(h) + rel[:, 1] * np.cos(h)
    return lateral, np.remainder(yaw - h + np.pi, 2 * np.pi) - np.pi
