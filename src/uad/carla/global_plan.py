"""The leaderboard's global plan as our route command (DESIGN.md §11: the command comes from the route).

The leaderboard hands the agent its route as GPS points, each with a RoadOption (CARLA's
`agents.navigation.local_planner.RoadOption`: VOID -1, LEFT 1, RIGHT 2, STRAIGHT 3, LANEFOLLOW 4,
CHANGELANELEFT 5, CHANGELANERIGHT 6) that says which manoeuvre the road at that point belongs to.
Mapping to our command (0 RIGHT, 1 LEFT, 2 STRAIGHT):

| RoadOption | command | why |
|---|---|---|
| LEFT, CHANGELANELEFT | 1 LEFT | our commands are the UniAD rule on the 3 s future (x <= -2 m); a 3.5 m lane change to the left passes it |
| RIGHT, CHANGELANERIGHT | 0 RIGHT | the same to the right (x >= 2 m) |
| STRAIGHT, LANEFOLLOW, VOID | 2 STRAIGHT | straight through a junction, or following the lane |

A run of consecutive points with a LEFT or RIGHT command is one manoeuvre, spanning its first to its
last point in route arc length: the town's turns. The command at the car's arc length is then the
town's rule, `uad.closed_loop.command.route_command`: the next manoeuvre not yet ended, if it starts
within the look-ahead (10 m), else STRAIGHT. The car's arc length is where the route, converted from
GPS into the car's frame, passes nearest to the car, searched in a window around the last one so that
a route passing near itself cannot make it jump.
"""

from __future__ import annotations

import numpy as np

from uad.carla.gnss import gps_to_xy
from uad.closed_loop.command import END_MARGIN, KIND_TO_COMMAND, LOOKAHEAD, route_command
from uad.data.synthetic.roads import LEFT_TURN, RIGHT_TURN, STRAIGHT
from uad.data.synthetic.targets import to_frame
from uad.geometry import STRAIGHT as STRAIGHT_COMMAND

ROAD_OPTION_NAMES = {
    -1: "VOID",
    1: "LEFT",
    2: "RIGHT",
    3: "STRAIGHT",
    4: "LANEFOLLOW",
    5: "CHANGELANELEFT",
    6: "CHANGELANERIGHT",
}
ROAD_OPTION_KIND = {
    "LEFT": LEFT_TURN,
    "CHANGELANELEFT": LEFT_TURN,
    "RIGHT": RIGHT_TURN,
    "CHANGELANERIGHT": RIGHT_TURN,
}


def road_option_name(option) -> str:
    """A RoadOption enum member, its name or its integer value -> its name."""
    if hasattr(option, "name"):
        return str(option.name)
    if isinstance(option, str):
        return option.upper()
    if int(option) not in ROAD_OPTION_NAMES:
        raise ValueError(f"global plan: unknown RoadOption value {option!r}; known {ROAD_OPTION_NAMES}")
    return ROAD_OPTION_NAMES[int(option)]


def road_option_kind(option) -> str:
    """The town's manoeuvre kind (left, right, straight) of a RoadOption."""
    name = road_option_name(option)
    if name not in ROAD_OPTION_NAMES.values():
        raise ValueError(
            f"global plan: unknown RoadOption {option!r}; known {list(ROAD_OPTION_NAMES.values())}"
        )
    return ROAD_OPTION_KIND.get(name, STRAIGHT)


def road_option_command(option) -> int:
    """RoadOption -> command (0 RIGHT, 1 LEFT, 2 STRAIGHT), the table above."""
    return KIND_TO_COMMAND.get(road_option_kind(option), STRAIGHT_COMMAND)


class RoutePlan:
    """The route in the agent's world frame (x east, y north) and the command at the car's position."""

    def __init__(
        self,
        global_plan_gps: list,
        lat_ref: float = 0.0,
        lon_ref: float = 0.0,
        lookahead: float = LOOKAHEAD,
        end_margin: float = END_MARGIN,
        window: float = 30.0,
    ):
        if len(global_plan_gps) < 2:
            raise ValueError(f"global plan: needs at least 2 points, got {len(global_plan_gps)}")
        lat = [p["lat"] for p, _ in global_plan_gps]
        lon = [p["lon"] for p, _ in global_plan_gps]
        self.points = gps_to_xy(lat, lon, lat_ref, lon_ref)  # (P, 2)
        self.kinds = [road_option_kind(o) for _, o in global_plan_gps]
        self.arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(self.points, axis=0), axis=1))])
        self.turns = []  # (s_start, s_end, kind) per run of LEFT or RIGHT points, as the town's Route.turns
        for i, kind in enumerate(self.kinds):
            if kind == STRAIGHT:
                continue
            if i > 0 and self.kinds[i - 1] == kind:  # the run goes on
                self.turns[-1] = (self.turns[-1][0], float(self.arc[i]), kind)
            else:
                self.turns.append((float(self.arc[i]), float(self.arc[i]), kind))
        self.lookahead, self.end_margin, self.window = float(lookahead), float(end_margin), float(window)
        self.s: float | None = None  # the car's arc length, tracked

    def in_ego_frame(self, pose: tuple) -> np.ndarray:
        """[P, 2] the route's points in the planning frame of pose (x, y, yaw): x right, y forward."""
        return to_frame(self.points, pose)

    def locate(self, route: np.ndarray) -> float:
        """Arc length of the car on the route, given the route in the car's frame [P, 2]: the nearest
        point to the origin, among the segments near the last position."""
        a, b = route[:-1], route[1:]
        seg = b - a
        length2 = np.maximum((seg**2).sum(1), 1e-12)
        t = np.clip(-(a * seg).sum(1) / length2, 0.0, 1.0)  # (P-1,) projection of the origin
        dist = np.linalg.norm(a + t[:, None] * seg, axis=1)
        s = self.arc[:-1] + t * np.sqrt(length2)
        if self.s is not None:
            near = (self.arc[1:] >= self.s - 5.0) & (self.arc[:-1] <= self.s + self.window)
            dist = np.where(near, dist, np.inf)
        self.s = float(s[int(np.argmin(dist))])
        return self.s

    def command(self, pose: tuple) -> int:
        """The route command (0 RIGHT, 1 LEFT, 2 STRAIGHT) for the car at world pose (x, y, yaw)."""
        return route_command(
            self.turns, self.locate(self.in_ego_frame(pose)), self.lookahead, self.end_margin
        )
