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
