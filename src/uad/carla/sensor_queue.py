"""CARLA sensor callbacks -> the leaderboard's sensor dict of one tick (what the agent's `run_step` and
`RawLogRecorder` take): `{sensor_id: (frame, data)}`.

CARLA calls each sensor's `listen` callback on its own client thread, in no fixed order, and a reading
may come after the client's `world.tick()` returned. `SensorQueue` collects the readings and hands
out a tick's dict only once every sensor has given that frame, so that a recorded frame never mixes
ticks; a sensor that stays silent is a `TimeoutError` that names it (a stuck camera should stop a
collection run, not write a log with holes). Older frames are dropped, later ones kept for their tick.

The converters give the numpy layouts of the leaderboard's sensor interface: a camera BGRA uint8
[H, W, 4], the IMU a float64 7-vector (accelerometer xyz, gyroscope xyz, compass), the GNSS
(lat, lon, alt). They copy: CARLA reuses a measurement's buffer once the callback returns.
"""

from __future__ import annotations

import queue
import time

import numpy as np


def camera_array(raw_data, height: int, width: int) -> np.ndarray:
    """[H, W, 4] BGRA uint8 of a `carla.Image`'s raw_data."""
    return np.frombuffer(raw_data, dtype=np.uint8).reshape(int(height), int(width), 4).copy()


def imu_array(accelerometer, gyroscope, compass: float) -> np.ndarray:
    """[7] accelerometer xyz (m/s^2), gyroscope xyz (rad/s), compass (rad) of a `carla.IMUMeasurement`."""
    a, g = accelerometer, gyroscope
    return np.array([a.x, a.y, a.z, g.x, g.y, g.z, compass], dtype=np.float64)


def gnss_array(latitude: float, longitude: float, altitude: float) -> np.ndarray:
    """[3] (lat, lon, alt) of a `carla.GnssMeasurement`."""
    return np.array([latitude, longitude, altitude], dtype=np.float64)


class SensorQueue:
    def __init__(self, sensor_ids, timeout: float = 10.0):
        self.ids = tuple(sensor_ids)
        if len(set(self.ids)) != len(self.ids):
            raise ValueError(f"sensor queue: sensor ids must be unique, got {list(self.ids)}")
        self.timeout = float(timeout)
        self.readings: queue.Queue = queue.Queue()  # (sensor_id, frame, data), filled by CARLA's threads
        self.ahead: dict[int, dict] = {}  # frame -> {sensor_id: data} of ticks not yet gathered

    def put(self, sensor_id: str, frame: int, data) -> None:
        """What a sensor callback calls (thread-safe)."""
        self.readings.put((sensor_id, int(frame), data))

    def drop(self) -> None:
        """Forget every reading so far (ticks that are not recorded)."""
        self.ahead.clear()
        while True:
            try:
                self.readings.get_nowait()
            except queue.Empty:
                return

    def gather(self, frame: int) -> dict:
        """`{sensor_id: (frame, data)}` of every sensor at `frame`; waits up to `timeout` s in all."""
        frame = int(frame)
        got = self.ahead.pop(frame, {})
        self.ahead = {f: d for f, d in self.ahead.items() if f > frame}
        deadline = time.monotonic() + self.timeout
        while len(got) < len(self.ids):
            try:
                sensor_id, at, data = self.readings.get(timeout=max(deadline - time.monotonic(), 0.0))
            except queue.Empty:
                missing = [i for i in self.ids if i not in got]
                raise TimeoutError(
                    f"CARLA collect: no reading of frame {frame} from sensor(s) {missing} within "
                    f"{self.timeout} s (got {sorted(got)}); is the server synchronous and rendering "
                    "(not -nullrhi, not no_rendering_mode)? sensor_timeout sets the wait"
                ) from None
            if sensor_id not in self.ids:
                raise KeyError(
                    f"sensor queue: reading from unknown sensor {sensor_id!r}; known {list(self.ids)}"
                )
            if at == frame:
                got[sensor_id] = data
            elif at > frame:
                self.ahead.setdefault(at, {})[sensor_id] = data
        return {i: (frame, got[i]) for i in self.ids}
