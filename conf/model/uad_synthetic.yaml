# CPU-sized UAD for the synthetic town (`make train`): EfficientNet-Lite0 from ImageNet, 64x112 input, BEV 32x32
# of 2 m cells, C=64, the paper's diamond inputs (CAN bus + ego status in the planner), views on.
# Plain node matching uad.model.config.UADConfig; build with UAD.from_dict(OmegaConf.to_container(cfg.model)).
bev_size: 32          # BEV cells per side (square grid); label/data configs interpolate ${model.bev_size}
half_range: 32.0      # metres from the ego to the BEV edge (3 s at 10 m/s fits); interpolated by label/data configs
channels: 64          # C, feature width everywhere
num_steps: 6          # T future steps (0.5 s each) = dreaming-decoder layers = ego queries
angular: true         # false: no-angular ablation, BEV cells act as sectors
theta: 4.0            # partition angle in degrees (K = 360 / theta), must divide 360
delta: 1.2            # direction-label threshold in metres
use_ego_status: true  # feed ego_status to the plan head (the paper's diamond rows; chosen on val, README)
use_target_point: false # feed the route's target point to the plan head (data.dataset.target_point; not the paper's input)
image_size: [64, 112] # expected input [H, W] (the data config owns the size; null = accept any)
compile: false        # torch.compile backbone + BEV encoder
channels_last: false  # channels_last memory format in the backbone
backbone:
  name: efficientnet_lite0 # any timm model with features_only; efficientnet_lite0 = timm's TF-ported tf_efficientnet_lite0
  pretrained: imagenet # none | imagenet | coco | nuimages -> <weights_dir>/<name>_<pretrained>.pth; efficientnet_lite0 + imagenet reads the pip package of the `pretrained` extra
  checkpoint: null    # explicit local weight file, wins over `pretrained`; nothing is downloaded
  weights_dir: weights # folder searched by `pretrained`
  out_indices: [2, 3, 4] # timm feature levels fed to the FPN (strides 8, 16, 32)
  frozen_stages: -1   # -1: train all (random init); 1 = stem + stage 1 frozen (BEVFormer)
  norm_eval: true     # BatchNorm in eval mode while training (true with pretrained weights)
  trunk_cache: 0      # images whose frozen-trunk features are kept in memory (0 = off; needs frozen_stages: 4)
encoder:
  layers: 1           # BEVFormer encoder layers
  heads: 4            # deformable-attention heads
  points: 2           # sampling points per head, level and pillar height (spatial cross-attention)
  temporal_points: 2  # sampling points per head and frame (temporal self-attention)
  pillar_heights: [-4.5, -2.17, 0.17, 2.5] # metres (z up, LiDAR origin) of each query's pillar points
  ffn_dim: 128        # encoder FFN hidden width
  chunk: 8192         # queries per grid_sample chunk (memory bound)
  can_bus: true        # BEVFormer CAN-bus embedding (ego motion + ego_status) on every BEV query (UniAD: on)
perception:
  heads: 4            # angular-query cross-attention heads
  ffn_dim: 128        # FFN hidden width after the angular cross-attention
decoder:
  window: 1           # neighbouring sectors each side in the circular update; -1 = all K
  circular_update: true # false: sector features stay F_a across layers (ablation)
  heads: 4            # decoder cross-attention heads
  min_std: 0.1        # sigma floor of the prior/posterior Gaussians
planner:
  heads: 4            # ego-query cross-attention heads
  prior: null         # null | ego_state_mlp | target_point_mlp: plan = that frozen baseline's plan (fitted on train) + the head's correction
  prior_residual_weight: 0.0  # imitation weight 1 + this x the sample's mean L2 (m) from the prior's plan; needs a prior
  activation: relu    # relu | leaky_relu: the hidden activation of the planner's MLPs (leaky units cannot die)
  path_read: false    # true: the head also reads F_b at the prior plan's waypoints (needs a prior; not the paper's head)
  brake_mode: false   # true: a braking plan mode picked by a classifier of "the expert brakes" (needs a prior; not the paper's head)
  brake_ratio: 0.7    # braking sample: the expert's 3 s reach < this x the prior plan's
  brake_pos_weight: 1.0  # weight of the braking samples in the classifier's BCE
loss:                 # weights of Eq. 7; 0 disables the term and its computation
  spat: 2.0           # angular objectness BCE
  drm: 0.1            # dreaming KL(posterior || prior)
  imi: 1.0            # imitation L1
  dir: 2.0            # direction CE
  cons: 1.0           # directional consistency L1
augment:
  rotations: [90, 180, 270] # degrees of the direction-aware views; [] = no directional augmentation
  command: keep        # rotated view's command: rederive (UniAD rule on the rotated GT) | keep (the original)
  heading_token: true  # tell the planner the ego's heading in the view (cos r, sin r), 0 at inference
  start_step: 0        # training step from which the rotated views are added
  original_weight: 0.5 # share of the original view in each supervised term (null: plain mean over views)
  consistency_grad: both # what L_cons moves: both plans (the paper's term) | rotated (the original plan is a fixed target)
  status_noise_speed: 0.0    # training-time noise on the ego status read (0 = off): relative std of velocity and speed
  status_noise_accel: 0.0    # std of the acceleration, m/s^2
  status_noise_yaw_rate: 0.0 # std of the yaw rate, rad/s
