"""Turns scored one by one: every junction passage of a route gets its own outcome.

A route's DS mixes its junctions with the straight road between them; the paper's direction-aware
claims (Tab. 5, Tab. 7) are about steering, so each passage (`Route.turns`: one connector per junction
crossed, right, left or straight) is judged on its own. A passage spans its connector plus `approach`
metres before it and `exit` metres after it (a wide turn that ends in the opposite lane of the new
road belongs to the turn); a connector the ego is already on when the agent takes over is not its
passage. Outcomes, the first that applies:

- `collided`: a collision (any actor) began while the ego was in the passage;
- `left_lane`: the ego was outside the route's lanes in the passage (`RouteMonitor`: off road, or
  the opposite lane outside the junction);
- `blocked`: the route ended (blocked, timeout, route deviation) before the ego came out of it;
- `in_lane`: it came out, none of the above;
- `not_reached`: the route ended before the passage began (counted, but not in the success rate).
"""

from __future__ import annotations

from dataclasses import dataclass

from uad.closed_loop.command import KIND_TO_COMMAND
from uad.geometry import COMMAND_NAMES, STRAIGHT

OUTCOMES = ("in_lane", "left_lane", "collided", "blocked", "not_reached")
APPROACH, EXIT = 5.0, 10.0  # m of the route before the connector and after it that belong to the passage


@dataclass
class Passage:
    command: str  # right | left | straight
    start: float  # m of route progress (from the take-over) where the passage begins
    end: float  # ... and where it ends
    entered: bool = False
    collided: bool = False
    left_lane: bool = False
    outcome: str | None = None  # set once the ego came out, or at the route's end

    def to_dict(self) -> dict:
        return {
            "command": self.command,
            "start_m": round(self.start, 2),
            "end_m": round(self.end, 2),
            "outcome": self.outcome,
        }


class JunctionMonitor:
    """Follows the ego's progress through the route's junction passages, step by step."""

    def __init__(self, turns: list, start: float, length: float):
        """turns: `Route.turns` (connector start, end, kind) in route arc length; the scored route is
        [start, start + length] of it. Progress is measured from `start`, as `RouteMonitor`'s."""
        self.passages = [
            Passage(
                COMMAND_NAMES[KIND_TO_COMMAND.get(kind, STRAIGHT)],
                max(a - start - APPROACH, 0.0),
                min(b - start + EXIT, length),
            )
            for a, b, kind in turns
            if start <= a < start + length  # a connector the agent drives from its approach on
        ]

    def update(self, progress: float, outside: bool, collision: bool) -> None:
        """After a step: the ego's route progress (m), whether it is outside the lanes now and whether
        a collision began in this step."""
        for p in self.passages:
            if p.outcome is not None or progress < p.start:
                continue
            p.entered = True
            p.collided |= collision
            p.left_lane |= outside
            if progress >= p.end:
                p.outcome = self._judged(p, came_out=True)

    def finish(self, completed: bool) -> list[dict]:
        """The outcome of every passage once the route has ended (completed: reached its end)."""
        for p in self.passages:
            if p.outcome is None:
                p.outcome = self._judged(p, came_out=completed) if p.entered else "not_reached"
        return [p.to_dict() for p in self.passages]

    @staticmethod
    def _judged(p: Passage, came_out: bool) -> str:
        if p.collided:
            return "collided"
        if p.left_lane:
            return "left_lane"
        return "in_lane" if came_out else "blocked"


def turn_counts(junctions: list[list[dict]]) -> dict:
    """{command: {outcome: count, passages, success}} over routes' passage lists; success is the share
    of the reached passages driven in lane (NaN when none was reached)."""
    out = {}
    for command in COMMAND_NAMES:
        counts = {o: 0 for o in OUTCOMES}
        for route in junctions:
            for p in route:
                if p["command"] == command:
                    counts[p["outcome"]] += 1
        reached = sum(counts.values()) - counts["not_reached"]
        out[command] = {
            **counts,
            "passages": reached,
            "success": counts["in_lane"] / reached if reached else float("nan"),
        }
    return out
