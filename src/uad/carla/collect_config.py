"""What `scripts/carla_collect.py` takes (conf/carla_collect.yaml): a checked `CollectConfig`.

Every bad value is refused before the script touches the server, with the key and the value named:
a long collection run should not die on a typo after loading a town. The rig is read (and checked)
by `uad.data.rig.load_rig` when the run starts.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields

WHERE = "CARLA collect config"


@dataclass
class CollectConfig:
    out: str = "???"  # folder of numbered logs (NNN/), a data.dataset.root
    host: str = "127.0.0.1"  # CARLA server
    port: int = 2000  # its RPC port (the server also uses port + 1 for sensor streams)
    timeout: float = 20.0  # s the client waits for the server (connect, load a town)
    town: str = "Town05"  # map to load (the paper's closed-loop town)
    tm_port: int = 8000  # Traffic Manager port
    vehicle: str = "vehicle.lincoln.mkz2017"  # ego blueprint: the leaderboard 1.0 ego car
    rig: str = "stp3"  # conf/rig/<name>.yaml or a path to a rig YAML
    episodes: int = 1  # one numbered log per episode, each from another spawn point
    seconds: float = 60.0  # s of simulation recorded per episode
    warmup: float = 2.0  # s driven before recording starts (the car settles on its wheels, TM starts)
    fixed_delta: float = 0.05  # s per synchronous tick (20 Hz, the leaderboard's)
    frame_interval: float = 0.1  # s between recorded camera frames (10 Hz); poses and CAN every tick
    vehicles: int = 30  # background vehicles on autopilot
    walkers: int = 20  # background pedestrians walking to random places
    seed: int = 0  # spawn points, blueprints, the Traffic Manager and the walkers
    sensor_timeout: float = 10.0  # s a tick may wait for every sensor's reading of its frame

    def __post_init__(self):
        if str(self.out) in ("", "???"):
            fail("out", self.out, "is required: the folder that receives the numbered logs")
        for key in ("port", "tm_port"):
            value = integer(self, key)
            if not 0 < value < 65536:
                fail(key, value, "must be a port in 1 ... 65535")
        if self.tm_port in (self.port, self.port + 1):
            fail("tm_port", self.tm_port, f"must differ from port {self.port} and port + 1 (the server's)")
        if integer(self, "episodes") < 1:
            fail("episodes", self.episodes, "must be >= 1")
        for key in ("vehicles", "walkers"):
            if integer(self, key) < 0:
                fail(key, getattr(self, key), "must be >= 0")
        integer(self, "seed")
        for key in ("timeout", "seconds", "fixed_delta", "frame_interval", "sensor_timeout"):
            if not number(self, key) > 0:
                fail(key, getattr(self, key), "must be > 0 s")
        if not number(self, "warmup") >= 0:
            fail("warmup", self.warmup, "must be >= 0 s")
        if self.fixed_delta > 0.1:  # CARLA's physics substeps (10 x 0.01 s) cover at most 0.1 s a tick
            fail("fixed_delta", self.fixed_delta, "must be <= 0.1 s for CARLA's physics substepping")
        if self.frame_interval < self.fixed_delta - 1e-9:
            fail("frame_interval", self.frame_interval, f"must be >= fixed_delta ({self.fixed_delta} s)")
        if self.seconds < 2 * self.fixed_delta:
            fail(
                "seconds", self.seconds, f"must cover two ticks (2 x fixed_delta = {2 * self.fixed_delta} s)"
            )
        if not str(self.vehicle).startswith("vehicle."):
            fail("vehicle", self.vehicle, "must be a vehicle blueprint id, e.g. vehicle.lincoln.mkz2017")
        for key in ("host", "town", "rig"):
            if not str(getattr(self, key)).strip():
                fail(key, getattr(self, key), "must not be empty")


def collect_config(values: Mapping) -> CollectConfig:
    """A `CollectConfig` from a mapping (the Hydra config); an unknown key is an error naming it."""
    known = [f.name for f in fields(CollectConfig)]
    unknown = sorted(set(values) - set(known))
    if unknown:
        raise ValueError(f"{WHERE}: unknown key(s) {unknown}; known: {known}")
    return CollectConfig(**dict(values))


def fail(key: str, value, why: str):
    raise ValueError(f"{WHERE}: {key} {why}, got {value!r}")


def integer(config: CollectConfig, key: str) -> int:
    """The field as an int; bools and non-integers are refused (a YAML `yes` is not a count)."""
    value = getattr(config, key)
    if isinstance(value, bool) or not isinstance(value, int):
        fail(key, value, "must be an integer")
    return value


def number(config: CollectConfig, key: str) -> float:
    value = getattr(config, key)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        fail(key, value, "must be a number")
    return float(value)
