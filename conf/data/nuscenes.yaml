# nuScenes through the official devkit (DESIGN.md §4.2):
#   python scripts/prepare_nuscenes.py --root /data/nuscenes --version v1.0-trainval   # once
#   python train.py experiment=uad_base data=nuscenes data.dataset.root=/data/nuscenes
_target_: uad.data.datamodule.UADDataModule
dataset:
  _target_: uad.data.nuscenes.NuScenesDataset
  _partial_: true           # the DataModule calls it with split=train|val|test and labeler=...
  root: ???                 # folder holding <version>/, samples/, maps/ (and can_bus/)
  version: v1.0-trainval    # v1.0-trainval | v1.0-mini | v1.0-test (splits: see uad.data.nuscenes.splits)
  image_size: ${model.image_size} # [H, W] the six cameras are resized to (intrinsics scaled to match)
  queue_length: 2           # frames per sample: current + history keyframes for the temporal BEV
  index_path: null          # compact index; null = <root>/uad_index_<version>.npz
  build_index: false        # true: build a missing index now instead of failing with the command
  occupancy_classes: vehicle # collision occupancy classes: vehicle (UniAD/VAD) | vehicle+pedestrian
  require_can_bus: true     # false: without can_bus/, ego_status comes from ego-pose differences
  can_bus_root: null        # parent folder of can_bus/ when it is not under root
  require_map: true         # false: without maps/expansion/, drivable_boundary is empty
  rig: nuscenes             # which cameras by name (conf/rig/): nuscenes (all 6) | stp3 (4); calibration from nuScenes
  split_map: null           # {train: ..., val: ..., test: ...} official split names for custom installs
labeler: ${labels}          # PretextLabeler (config group labels/, ROIs from detector/: cached or gt2d)
batch_size: 1               # per device (the paper: 1 per GPU at 1600x900)
val_batch_size: null        # null = batch_size
num_workers: 4              # DataLoader workers per device (JPEG decoding dominates)
pin_memory: true            # nuScenes runs on GPUs
persistent_workers: true    # keep workers (and the index they share) across epochs
seed: ${seed}                # shuffling order of the train split, a function of (seed, epoch)
