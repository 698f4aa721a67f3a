"""Open-loop planning metrics matching UniAD (NoAvg), ST-P3/VAD (TemAvg) and BEV-Planner, the
angular-objectness metrics, a per-flag breakdown and the paper-layout tables (docs/metrics.md).
The non-visual baselines scored with these metrics live in `uad.baselines`.
"""

from uad.metrics.aggregate import HORIZONS, PROTOCOL_KEYS, PROTOCOLS, aggregate
from uad.metrics.breakdown import FlagBreakdown, flags_of
from uad.metrics.objectness import ObjectnessMetrics, plot_objectness_curves
from uad.metrics.occupancy import (
    FINE_GRID,
    boundary_from_polygons,
    occupancy_from_boxes,
    upsample_occupancy,
)
from uad.metrics.per_step import (
    collisions_bevplanner,
    collisions_uniad,
    intersections_bevplanner,
    l2_per_step,
)
from uad.metrics.planning_accumulator import PlanningMetrics
from uad.metrics.tables import (
    braking_table,
    command_table,
    comparison_table,
    latex_table,
    protocol_table,
    protocol_tables,
)

__all__ = [
    "FINE_GRID",
    "HORIZONS",
    "PROTOCOLS",
    "PROTOCOL_KEYS",
    "FlagBreakdown",
    "ObjectnessMetrics",
    "PlanningMetrics",
    "aggregate",
    "braking_table",
    "comparison_table",
    "flags_of",
    "boundary_from_polygons",
    "command_table",
    "collisions_bevplanner",
    "collisions_uniad",
    "intersections_bevplanner",
    "l2_per_step",
    "latex_table",
    "occupancy_from_boxes",
    "plot_objectness_curves",
    "protocol_table",
    "protocol_tables",
    "upsample_occupancy",
]
