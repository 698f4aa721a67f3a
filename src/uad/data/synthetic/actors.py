"""Actor classes of the town: per-class size and colour distributions, and the actor table.

Fine classes are `uad.classes.CLASSES`; sizes (length, width, height in metres) roughly follow the
nuScenes class statistics; colours are drawn from per-class palettes so a detector (or a person
looking at the preview) can tell the classes apart by appearance, not only by shape.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from uad.classes import class_index

# class -> (mean (l, w, h), std (l, w, h))
SIZES = {
    "car": ((4.6, 1.95, 1.65), (0.35, 0.1, 0.12)),
    "truck": ((7.5, 2.5, 3.0), (1.2, 0.15, 0.3)),
    "bus": ((11.0, 2.9, 3.4), (0.8, 0.08, 0.15)),
    "trailer": ((11.5, 2.9, 3.8), (1.2, 0.1, 0.2)),
    "construction_vehicle": ((6.5, 2.8, 3.1), (0.8, 0.2, 0.3)),
    "motorcycle": ((2.1, 0.8, 1.5), (0.15, 0.08, 0.08)),
    "bicycle": ((1.75, 0.6, 1.3), (0.1, 0.05, 0.08)),
    "pedestrian": ((0.7, 0.65, 1.75), (0.08, 0.08, 0.1)),
    "barrier": ((2.0, 0.5, 1.0), (0.3, 0.06, 0.08)),
    "traffic_cone": ((0.42, 0.42, 0.8), (0.04, 0.04, 0.08)),
}
# class -> palette of RGB base colours in [0, 1] (one is picked, then jittered)
PALETTES = {
    "car": [
        (0.9, 0.9, 0.92),
        (0.1, 0.1, 0.12),
        (0.6, 0.62, 0.65),
        (0.4, 0.42, 0.45),
        (0.7, 0.1, 0.1),
        (0.12, 0.22, 0.55),
        (0.15, 0.35, 0.2),
        (0.75, 0.68, 0.5),
    ],
    "truck": [(0.92, 0.92, 0.9), (0.7, 0.72, 0.74), (0.85, 0.45, 0.1), (0.2, 0.3, 0.6)],
    "bus": [(0.8, 0.15, 0.12), (0.15, 0.3, 0.7), (0.9, 0.75, 0.15), (0.9, 0.9, 0.9)],
    "trailer": [(0.88, 0.88, 0.86), (0.6, 0.6, 0.62)],
    "construction_vehicle": [(0.95, 0.75, 0.1), (0.95, 0.55, 0.1)],
    "motorcycle": [(0.1, 0.1, 0.1), (0.7, 0.1, 0.1), (0.2, 0.2, 0.5)],
    "bicycle": [(0.1, 0.5, 0.7), (0.8, 0.2, 0.2), (0.2, 0.2, 0.2)],
    "pedestrian": [
        (0.8, 0.2, 0.2),
        (0.2, 0.4, 0.8),
        (0.9, 0.8, 0.2),
        (0.3, 0.7, 0.3),
        (0.95, 0.95, 0.95),
        (0.6, 0.3, 0.7),
    ],
    "barrier": [(0.9, 0.25, 0.1)],
    "traffic_cone": [(1.0, 0.45, 0.05)],
}
MOVING_VEHICLES = (("car", 0.72), ("truck", 0.09), ("bus", 0.05), ("motorcycle", 0.07), ("bicycle", 0.07))
PARKED_VEHICLES = (("car", 0.8), ("truck", 0.1), ("trailer", 0.05), ("construction_vehicle", 0.05))
# desired speed range (m/s) per moving class
SPEEDS = {"bicycle": (4.0, 6.0), "bus": (6.0, 9.0), "truck": (6.0, 10.0)}
DEFAULT_SPEED = (7.0, 12.0)


def pick_class(rng: np.random.Generator, table) -> str:
    names, probs = zip(*table)
    return names[int(rng.choice(len(names), p=np.asarray(probs) / sum(probs)))]


def sample_size(rng: np.random.Generator, name: str) -> np.ndarray:
    mean, std = SIZES[name]
    return np.maximum(np.asarray(mean) + rng.normal(size=3) * np.asarray(std), 0.2 * np.asarray(mean))


def sample_colour(rng: np.random.Generator, name: str) -> np.ndarray:
    palette = PALETTES[name]
    base = np.asarray(palette[int(rng.integers(len(palette)))])
    return np.clip(base + rng.normal(scale=0.04, size=3), 0.0, 1.0)


def desired_speed(rng: np.random.Generator, name: str) -> float:
    lo, hi = SPEEDS.get(name, DEFAULT_SPEED)
    return float(rng.uniform(lo, hi))


@dataclass
class ActorTable:
    """Static attributes of every actor of a scene; row a is instance id a."""

    names: list = field(default_factory=list)
    sizes: list = field(default_factory=list)
    colours: list = field(default_factory=list)

    def add(self, rng: np.random.Generator, name: str) -> int:
        self.names.append(name)
        self.sizes.append(sample_size(rng, name))
        self.colours.append(sample_colour(rng, name))
        return len(self.names) - 1

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(label long [A] into CLASSES, size float [A, 3], colour float [A, 3])."""
        labels = np.array([class_index(n) for n in self.names], dtype=np.int64)
        return labels, np.array(self.sizes).reshape(-1, 3), np.array(self.colours).reshape(-1, 3)
