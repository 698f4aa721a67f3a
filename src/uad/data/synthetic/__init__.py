"""The synthetic town (DESIGN.md §4.1): a procedural, deterministic driving world rendered for a camera
rig of conf/rig/ (the nuScenes six by default), so the whole pipeline runs on a CPU without a download.

Components, one per file: `roads` (network, lanes, routes), `map` (road polygons, map raster),
`buildings`, `actors` (classes, sizes, colours), `spawn` (who starts where), `pedestrians`,
`traffic` (IDM lane following), `expert` (ego route, kinematics), `simulation` (10 Hz scene),
`rig` (cameras), `projection` and `render` (ray caster), `targets` (labels for one keyframe),
`cache` (on-disk samples), `dataset` (`SyntheticTownDataset`).
"""

from uad.data.synthetic.dataset import SyntheticTownDataset
from uad.data.synthetic.rig import CameraRig
from uad.data.synthetic.simulation import Scene, simulate_scene

__all__ = ["CameraRig", "Scene", "SyntheticTownDataset", "simulate_scene"]
