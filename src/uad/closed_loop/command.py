"""The driving command from the route, not from the future (DESIGN.md §11).

The leaderboard hands an agent a global plan whose waypoints carry a RoadOption; an agent uses the
option of the manoeuvre it is approaching. Here a route is the town's `Route`: its connectors (one per
junction crossed: straight, left or right, with their arc-length span) are the manoeuvres. At route
arc length s the command is the kind of the next connector that has not yet ended (its end minus
`end_margin`), provided it starts within `lookahead` metres; otherwise STRAIGHT. Index order as
everywhere: 0 RIGHT, 1 LEFT, 2 STRAIGHT.

Open-loop samples derive the command from the expert's future instead (UniAD rule: x at the last valid
step, +-2 m). `command_agreement` measures how often the two agree on simulated scenes, which is how
the default look-ahead was chosen (`scripts/data_stats.py --command-grid` prints the sweep that
docs/closed_loop.md quotes).
"""

from __future__ import annotations

import numpy as np
import torch

from uad.data.synthetic.roads import LEFT_TURN, RIGHT_TURN, Route
from uad.geometry import LEFT, RIGHT, STRAIGHT, command_from_trajectory

KIND_TO_COMMAND = {RIGHT_TURN: RIGHT, LEFT_TURN: LEFT}
LOOKAHEAD, END_MARGIN = 10.0, 0.0  # m, chosen by `command_agreement` on the train split (docs/closed_loop.md)


def route_command(turns: list, s: float, lookahead: float = LOOKAHEAD, end_margin: float = END_MARGIN) -> int:
    """Command at route arc length s; `turns` is `Route.turns`: (s_start, s_end, kind) in route order."""
    for start, end, kind in turns:
        if end - end_margin > s:
            return KIND_TO_COMMAND.get(kind, STRAIGHT) if start - lookahead <= s else STRAIGHT
    return STRAIGHT


def arc_positions(route: Route, xy: np.ndarray, window: float = 30.0) -> np.ndarray:
    """Arc length on the route of each of a sequence of points [N, 2] that follow it in order (a
    windowed nearest-point search, so that a route passing near itself cannot make s jump)."""
    points, step = route.path.points, route.path.step
    out, i = np.zeros(len(xy)), 0
    span = int(window / step)
    for n, p in enumerate(xy):
        lo = max(i - 2, 0)
        seg = points[lo : lo + span]
        i = lo + int(np.argmin(((seg - p) ** 2).sum(1)))
        out[n] = i * step
    return out


def scene_route_commands(scene, lookahead: float = LOOKAHEAD, end_margin: float = END_MARGIN) -> np.ndarray:
    """Route command [K] at every keyframe of a simulated open-loop scene."""
    s = arc_positions(scene.route, scene.ego_xy)[scene.keyframe_steps]
    return np.array([route_command(scene.route.turns, float(v), lookahead, end_margin) for v in s])


def scene_future_commands(scene) -> np.ndarray:
    """The open-loop command [K] (UniAD rule on the GT future) at every keyframe of a scene."""
    from uad.data.synthetic import targets

    trajs = [targets.trajectory(scene, k) for k in range(scene.num_keyframes)]
    traj, mask = torch.stack([t for t, _ in trajs]), torch.stack([m for _, m in trajs])
    return command_from_trajectory(traj, mask).numpy()


def command_agreement(scenes: list, lookaheads, end_margins, per_speed: bool = False) -> dict:
    """{(lookahead, end_margin): (share of keyframes where route and future command agree, per
    future-command share {0,1,2})} over the keyframes of the given open-loop scenes. With `per_speed`
    a look-ahead is in seconds: at each keyframe it is that times the expert's speed there (metres),
    the variant the fixed default was weighed against (docs/closed_loop.md)."""
    future = np.concatenate([scene_future_commands(sc) for sc in scenes])
    s_all = [arc_positions(sc.route, sc.ego_xy)[sc.keyframe_steps] for sc in scenes]
    speeds = [
        sc.ego_status["speed"][sc.keyframe_steps] if per_speed else np.ones(len(s))
        for sc, s in zip(scenes, s_all)
    ]
    out = {}
    for d in lookaheads:
        for e in end_margins:
            route = np.concatenate(
                [
                    [route_command(sc.route.turns, float(v), d * float(u), e) for v, u in zip(s, speed)]
                    for sc, s, speed in zip(scenes, s_all, speeds)
                ]
            )
            per = {
                c: float((route[future == c] == c).mean()) if (future == c).any() else float("nan")
                for c in range(3)
            }
            out[(float(d), float(e))] = (float((route == future).mean()), per)
    return out
