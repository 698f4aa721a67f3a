# The paper's main UAD: ResNet-101, 1600x900 input, BEV 200x200, C=256, theta 4 deg, 6 encoder layers.
# Plain node matching uad.model.config.UADConfig; build with UAD.from_dict(OmegaConf.to_container(cfg.model)).
bev_size: 200         # BEV cells per side (square grid); label/data configs interpolate ${model.bev_size}
half_range: 51.2      # metres from the ego to the BEV edge; interpolated by label/data configs
channels: 256         # C, feature width everywhere
num_steps: 6          # T future steps (0.5 s each) = dreaming-decoder layers = ego queries
angular: true         # false: no-angular ablation, BEV cells act as sectors
theta: 4.0            # partition angle in degrees (K = 360 / theta), must divide 360
delta: 1.2            # direction-label threshold in metres
use_ego_status: false # feed ego_status to the plan head (the paper's diamond rows)
use_target_point: false # feed the route's target point to the plan head (data.dataset.target_point; not the paper's input)
image_size: [900, 1600] # expected input [H, W] (the data config owns the size; null = accept any)
compile: false        # torch.compile backbone + BEV encoder
channels_last: false  # channels_last memory format in the backbone
backbone:
  name: resnet101     # any timm model with features_only
  pretrained: imagenet # none | imagenet | coco | nuimages -> <weights_dir>/<name>_<pretrained>.pth
  checkpoint: null    # explicit local weight file, wins over `pretrained`; nothing is downloaded
  weights_dir: weights # folder searched by `pretrained`
  out_indices: [2, 3, 4] # timm feature levels fed to the FPN (strides 8, 16, 32)
  frozen_stages: 1    # stem + stage 1 get no gradient (BEVFormer); -1 trains all
  norm_eval: true     # BatchNorm keeps its statistics while training (BEVFormer)
encoder:
  layers: 6           # BEVFormer encoder layers
  heads: 8            # deformable-attention heads
  points: 2           # sampling points per head, level and pillar height (spatial cross-attention)
  temporal_points: 4  # sampling points per head and frame (temporal self-attention)
  pillar_heights: [-4.5, -2.17, 0.17, 2.5] # metres (z up, LiDAR origin) of each query's pillar points
  ffn_dim: 512        # encoder FFN hidden width
  chunk: 8192         # queries per grid_sample chunk (memory bound)
  can_bus: true        # BEVFormer CAN-bus embedding (ego motion + ego_status) on every BEV query (UniAD: on)
perception:
  heads: 8            # angular-query cross-attention heads
  ffn_dim: 512        # FFN hidden width after the angular cross-attention
decoder:
  window: 1           # neighbouring sectors each side in the circular update; -1 = all K
  circular_update: true # false: sector features stay F_a across layers (ablation)
  heads: 8            # decoder cross-attention heads
  min_std: 0.1        # sigma floor of the prior/posterior Gaussians
planner:
  heads: 8            # ego-query cross-attention heads
loss:                 # weights of Eq. 7; 0 disables the term and its computation
  spat: 2.0           # angular objectness BCE
  drm: 0.1            # dreaming KL(posterior || prior)
  imi: 1.0            # imitation L1
  dir: 2.0            # direction CE
  cons: 1.0           # directional consistency L1
augment:
  rotations: [90, 180, 270] # degrees of the direction-aware views; [] = no directional augmentation
  command: rederive    # rotated view's command: rederive (UniAD rule on the rotated GT) | keep (the original)
  heading_token: false # tell the planner the ego's heading in the view (cos r, sin r), 0 at inference
  start_step: 0        # training step from which the rotated views are added
  original_weight: null # share of the original view in each supervised term (null: plain mean over views)
  consistency_grad: both # what L_cons moves: both plans (the paper's term) | rotated (the original plan is a fixed target)
  status_noise_speed: 0.0    # training-time noise on the ego status read (0 = off): relative std of velocity and speed
  status_noise_accel: 0.0    # std of the acceleration, m/s^2
  status_noise_yaw_rate: 0.0 # std of the yaw rate, rad/s
