"""What the leaderboard hands a CARLA agent, built by hand for tests: RoadOption, GPS fixes of map
locations, the compass, a dense global plan (no simulator, no mock of one)."""

import math
from enum import IntEnum

EARTH_RADIUS = 6378137.0
RAW_LOG_ENTRIES = ["calibration.json", "cameras", "can.csv", "ego_poses.csv"]  # what one raw log folder holds


class RoadOption(IntEnum):
    """The values of CARLA's agents.navigation.local_planner.RoadOption (what the leaderboard passes)."""

    VOID = -1
    LEFT = 1
    RIGHT = 2
    STRAIGHT = 3
    LANEFOLLOW = 4
    CHANGELANELEFT = 5
    CHANGELANERIGHT = 6


def carla_to_gps(x: float, y: float, lat_ref: float = 0.0, lon_ref: float = 0.0) -> dict:
    """What CARLA's GNSS reads at map location (x, y) (left-handed, y south): Mercator around the
    geo-reference, written forward here (the agent inverts it)."""
    scale = math.cos(math.radians(lat_ref))
    mx = scale * math.radians(lon_ref) * EARTH_RADIUS + x
    my = scale * EARTH_RADIUS * math.log(math.tan(math.radians(90.0 + lat_ref) / 2)) - y
    lon = math.degrees(mx / (EARTH_RADIUS * scale))
    lat = math.degrees(2 * math.atan(math.exp(my / (EARTH_RADIUS * scale)))) - 90.0
    return {"lat": lat, "lon": lon, "z": 0.0}


def carla_compass(yaw_deg: float) -> float:
    """CARLA's compass (rad, clockwise from north = CARLA -y) of a car with CARLA yaw (deg, clockwise from +x)."""
    return math.radians(yaw_deg + 90.0) % (2 * math.pi)


def left_turn_plan():
    """A dense leaderboard-style plan (1 m apart) in CARLA coordinates: 60 m north (LANEFOLLOW), a
    left quarter circle of radius 10 m (LEFT, 16 points), then 40 m west (LANEFOLLOW)."""
    points = [(0.0, -float(i), RoadOption.LANEFOLLOW) for i in range(60)]  # north = CARLA -y
    for k in range(16):
        a = math.radians(6.0 * k)  # centre at (-10, -60): from (0, -60) turning left to (-10, -70)
        points.append((-10.0 + 10.0 * math.cos(a), -60.0 - 10.0 * math.sin(a), RoadOption.LEFT))
    points += [(-10.0 - float(i), -70.0, RoadOption.LANEFOLLOW) for i in range(1, 41)]
    return [(carla_to_gps(x, y), option) for x, y, option in points]
