"""Agents x routes: run every agent on every route of a set, write the files, return the summaries.

With `workers` > 1 the routes of each agent run in that many forked processes (`map_routes`); every
route is a pure function of (agent, route, config), so the results and files equal a serial run's.
"""

from __future__ import annotations

from pathlib import Path

from uad.closed_loop.animation import RouteAnimation
from uad.closed_loop.parallel import map_routes
from uad.closed_loop.report import write_route
from uad.closed_loop.runner import ClosedLoopConfig, run_route
from uad.closed_loop.score import summarize


def evaluate_agents(
    agents,
    routes,
    config: ClosedLoopConfig | None = None,
    out_dir=None,
    animate: bool = False,
    animation: dict | None = None,
    log=print,
    workers: int = 1,
) -> tuple[dict, dict]:
    """({agent name: summary}, {agent name: [RouteResult]}) in the order of `agents`; with `out_dir`
    one JSON (and with `animate` one GIF) per agent and route under out_dir/<agent>/."""
    summaries, results = {}, {}
    for agent in agents:

        def drive(spec, agent=agent):
            recorder = RouteAnimation(f"{agent.name} {spec.name}", **(animation or {})) if animate else None
            result = run_route(agent, spec, config, recorder)
            if out_dir is not None:
                extra = {
                    "town_seed": spec.seed,
                    "scene_index": spec.index,
                    "variation": spec.variation,
                    "turns": list(spec.turns),
                }
                write_route(result, Path(out_dir), extra)
                if recorder is not None:
                    recorder.save(Path(out_dir) / agent.name / f"{spec.name}.gif")
            return result

        results[agent.name] = map_routes(drive, routes, workers)
        for spec, result in zip(routes, results[agent.name]):
            s = result.score
            log(
                f"{agent.name:>18} {spec.name}: DS {s['ds']:5.1f}  RC {s['rc']:5.1f}  penalty {s['penalty']:.2f}  "
                f"outside {100 * s['outside_share']:4.1f} %  {result.end:<15} {result.duration:5.1f} s sim, "
                f"{result.timing['total']:5.1f} s wall"
            )
        summaries[agent.name] = summarize(results[agent.name])
    return summaries, results
