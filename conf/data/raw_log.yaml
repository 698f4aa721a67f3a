# Unlabeled camera logs (docs/raw_logs.md): frames, calibration, ego poses, optional CAN/IMU; no labels.
#   python scripts/export_raw_log.py town --out /data/raw_logs/town --scenes 0 1 2   # or your own fleet logs
#   python scripts/pseudo_labels.py data=raw_log data.dataset.root=/data/raw_logs/town cache_dir=/data/roi/town
#   python train.py data=raw_log data.dataset.root=/data/raw_logs/town detector=cached detector.cache_dir=/data/roi/town
_target_: uad.data.datamodule.UADDataModule
dataset:
  _target_: uad.data.raw_log.RawLogDataset
  _partial_: true           # the DataModule calls it with split=train|val|test and labeler=...
  root: ???                 # a folder of log folders (or one log folder)
  splits:                   # log names per split; null = every log under root
    train: null
    val: null
    test: null
  image_size: ${model.image_size} # [H, W] the cameras are resized to (intrinsics scaled to match)
  queue_length: 2           # frames per sample: current + history keyframes for the temporal BEV
  keyframe_interval_s: 0.5  # keyframe rate of the model (2 Hz); trajectories step by it too
  match_tolerance_s: 0.05   # a camera's frame must lie this close to each keyframe (else an error)
                            # (a log with keyframes.csv, e.g. a nuScenes export, uses neither)
  can_max_gap_s: 0.5        # ego_status from the nearest can.csv row this close, else from pose differences
labeler: ${labels}          # PretextLabeler; ROIs from detector=grounding_dino or cached (no GT boxes here)
batch_size: 1               # per device
val_batch_size: null        # null = batch_size
num_workers: 2              # DataLoader workers (image decoding dominates)
pin_memory: false           # true when training on a GPU
persistent_workers: true
seed: ${seed}                # shuffling order of the train split, a function of (seed, epoch)
