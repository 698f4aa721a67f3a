# AdamW as in UniAD / BEVFormer; the backbone's lr is scaled by `backbone_lr_mult` (train.yaml).
_target_: torch.optim.AdamW
_partial_: true
lr: 2.0e-4
weight_decay: 0.01
