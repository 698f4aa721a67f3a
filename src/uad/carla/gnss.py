"""Where the car is, from what the leaderboard lets a sensors-track agent read: GNSS and the compass.

World frame of the agent: x east, y north (metres), yaw counter-clockwise from east: the town's
convention, so `uad.data.synthetic.targets.to_frame` maps world points into the planning frame.

CARLA turns a map location into latitude / longitude with a spherical Mercator projection around the
map's geo-reference (lat_ref, lon_ref; 0, 0 for the leaderboard towns), scaled by cos(lat_ref); east
is CARLA's +x and north is CARLA's -y. `gps_to_xy` inverts that projection, so the GNSS fix and the
route's GPS points land in the same metric frame. The compass reads radians clockwise from north.
"""

from __future__ import annotations

import math

import numpy as np

EARTH_RADIUS = 6378137.0  # m, equatorial (the projection CARLA uses)


def mercator(lat, lon, lat_ref: float = 0.0) -> np.ndarray:
    """[..., 2] (east, north) Mercator metres of latitude / longitude in degrees."""
    scale = math.cos(math.radians(lat_ref))
    lat, lon = np.asarray(lat, dtype=np.float64), np.asarray(lon, dtype=np.float64)
    east = scale * np.radians(lon) * EARTH_RADIUS
    north = scale * EARTH_RADIUS * np.log(np.tan(np.radians(90.0 + lat) / 2))
    return np.stack([east, north], -1)


def gps_to_xy(lat, lon, lat_ref: float = 0.0, lon_ref: float = 0.0) -> np.ndarray:
    """[..., 2] world (x east, y north) metres of GPS points, relative to the map's geo-reference."""
    return mercator(lat, lon, lat_ref) - mercator(lat_ref, lon_ref, lat_ref)


def compass_to_yaw(compass: float) -> float:
    """CARLA compass (rad, clockwise from north) -> yaw (rad, counter-clockwise from east), in (-pi, pi]."""
    return math.remainder(math.pi / 2 - float(compass), 2 * math.pi)


class PositionFilter:
    """GNSS blended with dead reckoning, for a pose that is steady from tick to tick.

    The leaderboard 1.0 adds noise to every GNSS fix (5e-6 deg, about 0.56 m per axis); re-expressing
    the held plan with such a pose would jitter the steering each tick. Each tick the position moves
    with the speedometer along the compass heading (the speed of the rear axle; the point `offset`
    ahead of it also swings sideways while turning), then takes `gain` of the GNSS innovation. With
    fixes at 20 Hz and gain 0.05 the noise shrinks to sqrt(g / (2 - g)) = 16 % of a fix's and a
    GNSS-vs-odometry offset decays within about 1 s; gain 1 is the raw GNSS.
    """

    def __init__(self, gain: float = 0.05, offset: float = 0.0):
        if not 0 < gain <= 1:
            raise ValueError(f"GNSS filter: gain must be in (0, 1], got {gain}")
        self.gain, self.offset = float(gain), float(offset)
        self.xy: np.ndarray | None = None  # filtered position of the planning-frame origin (x east, y north)
        self.last: tuple[float, float] | None = None  # (timestamp, yaw) of the last update

    def update(self, fix: np.ndarray, yaw: float, speed: float, timestamp: float) -> np.ndarray:
        fix = np.asarray(fix, dtype=np.float64)
        if self.xy is None:
            self.xy = fix
        else:
            t0, yaw0 = self.last
            mid = yaw0 + 0.5 * math.remainder(yaw - yaw0, 2 * math.pi)
            heading = np.array([math.cos(mid), math.sin(mid)])
            swing = self.offset * np.array([math.cos(yaw) - math.cos(yaw0), math.sin(yaw) - math.sin(yaw0)])
            predicted = self.xy + speed * (timestamp - t0) * heading + swing
            self.xy = predicted + self.gain * (fix - predicted)
        self.last = (float(timestamp), float(yaw))
        return self.xy
