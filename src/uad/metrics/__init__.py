"""Open-loop planning metrics matching UniAD (NoAvg), ST-P3/VAD (TemAvg) and BEV-Planner, the
angular-objectness metrics, the mean-trajectory baseline and the paper-layout tables (docs/metrics.md).
"""

from uad.metrics.aggregate import HORIZONS, PROTOCOL_KEYS, PROTOCOLS, aggregate
from uad.metrics.occupancy import (
    FINE_GRID,
    boundary_from_polygons,
    occupancy_from_boxes,
    upsample_occupancy,
)
from uad.metrics.planning import (
    collisions_bevplanner,
    collisions_uniad,
    intersections_bevplanner,
    l2_per_step,
)

__all__ = [
    "FINE_GRID",
    "HORIZONS",
    "PROTOCOLS",
    "PROTOCOL_KEYS",
    "aggregate",
    "boundary_from_polygons",
    "collisions_bevplanner",
    "collisions_uniad",
    "intersections_bevplanner",
    "l2_per_step",
    "occupancy_from_boxes",
    "upsample_occupancy",
]
