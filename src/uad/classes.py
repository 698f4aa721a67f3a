"""Object classes shared by every data source, ROI source and metric.

Fine classes follow the nuScenes detection names so that both data sources speak the same language.
Class *groups* are what the open-set detector is prompted with (paper: vehicle, pedestrian, barrier);
an ROI's `label` is the index of its group in `GROUPS`.
"""

CLASSES = (
    "car",
    "truck",
    "bus",
    "trailer",
    "construction_vehicle",
    "motorcycle",
    "bicycle",
    "pedestrian",
    "barrier",
    "traffic_cone",
)
GROUPS = ("vehicle", "pedestrian", "barrier")

# fine class -> group name (cones count as barriers: both are static obstacles the prompt "barrier" finds)
CLASS_TO_GROUP = {
    "car": "vehicle",
    "truck": "vehicle",
    "bus": "vehicle",
    "trailer": "vehicle",
    "construction_vehicle": "vehicle",
    "motorcycle": "vehicle",
    "bicycle": "vehicle",
    "pedestrian": "pedestrian",
    "barrier": "barrier",
    "traffic_cone": "barrier",
}
CLASS_GROUP_INDEX = tuple(GROUPS.index(CLASS_TO_GROUP[name]) for name in CLASSES)

# classes whose footprints make the collision occupancy (UniAD/VAD: vehicles only)
METRIC_CLASSES = {
    "vehicle": ("car", "truck", "bus", "trailer", "construction_vehicle", "motorcycle", "bicycle"),
    "vehicle+pedestrian": (
        "car",
        "truck",
        "bus",
        "trailer",
        "construction_vehicle",
        "motorcycle",
        "bicycle",
        "pedestrian",
    ),
}


def class_index(name: str) -> int:
    """Index of a fine class name; raises with the known names when unknown."""
    if name not in CLASSES:
        raise ValueError(f"unknown object class {name!r}; known classes: {', '.join(CLASSES)}")
    return CLASSES.index(name)


def metric_class_mask(selection: str) -> list[bool]:
    """Per fine class, whether it counts for the collision occupancy under `selection`."""
    if selection not in METRIC_CLASSES:
        raise ValueError(
            f"unknown metric class selection {selection!r}; choose one of {list(METRIC_CLASSES)}"
        )
    chosen = METRIC_CLASSES[selection]
    return [name in chosen for name in CLASSES]
