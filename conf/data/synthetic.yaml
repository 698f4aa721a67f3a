# The built-in synthetic town (DESIGN.md §4.1): procedural roads, traffic and an ego expert rendered
# for a camera rig of conf/rig/ (default the nuScenes six) on the CPU, no download. `python scripts/preview.py data=synthetic`
_target_: uad.data.datamodule.UADDataModule
dataset:
  _target_: uad.data.synthetic.SyntheticTownDataset
  _partial_: true           # the DataModule calls it with split=train|val|test and labeler=...
  image_size: ${model.image_size} # [H, W] of every camera image (intrinsics follow)
  queue_length: 2           # frames per sample: current + history keyframes (0.5 s apart) for the temporal BEV
  num_scenes:               # scenes per split; each scene is 20 s = 40 keyframes = 40 samples
    train: 48
    val: 8
    test: 8
  seeds:                    # one seed per split; must differ (disjoint towns); sample = f(seed, scene, keyframe)
    train: 1001
    val: 2002
    test: 3003
  occupancy_classes: vehicle # collision occupancy classes: vehicle (UniAD/VAD) | vehicle+pedestrian
  cache_dir: null           # folder for rendered samples (about 0.5 MB each); null = render on demand
  box_range: 60.0           # GT 3D / 2D boxes for actors within this distance of the ego (m)
  render_range: 100.0       # actors beyond this distance are not drawn (m)
  scene_cache: 64           # simulated scenes kept per worker process (LRU)
  rig: nuscenes             # cameras (conf/rig/): nuscenes (6) | stp3 (4, the paper's CARLA setting) | a rig YAML path
  recovery: null            # train split only: the expert's disturbed drives (uad.closed_loop.recovery.RecoveryConfig), e.g. {episodes: 48}
  raster_splits: [train, val, test] # splits whose samples carry the evaluation rasters (occupancy, road boundary: a third of a sample's cost)
  target_point: null        # metres of route ahead: every sample gets the route's target point (a non-camera input, uad.data.synthetic.target_point); null = off
  crossers: 0               # train split only: extra pedestrians crossing the ego's route per scene (uad.data.synthetic.spawn)
  driven: []                # train split only: drive round files added to it (e.g. aggregation rounds, scripts/aggregate.py)
labeler: ${labels}          # PretextLabeler (config group labels/) or null: no rois / bev_mask
batch_size: 4               # training batch size
val_batch_size: null        # null = batch_size
num_workers: 2              # DataLoader workers (each simulates and renders on one thread)
pin_memory: false           # true when training on a GPU
persistent_workers: true    # keep workers (and their scene caches) across epochs
seed: ${seed}                # shuffling order of the train split, a function of (seed, epoch)
driven_share: null          # null = uniform draws; a share in (0, 1) of the train draws from its aggregation rounds
