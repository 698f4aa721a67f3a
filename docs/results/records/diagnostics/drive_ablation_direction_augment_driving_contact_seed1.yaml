stop_release:
  hold_ticks: 20
  creep_ticks: 4
checkpoint: last.ckpt
calibration:
  share: 0.05
  batches: 80
  split: val
  early_cut_shares:
    '0.05': 0.5625
    '0.10': 0.3
    '0.15': 0.1625
    '0.20': 0.1063
    '0.25': 0.0875
    '0.30': 0.05
    '0.35': 0.0375
    '0.40': 0.0188
    '0.45': 0.0
    '0.50': 0.0
    '0.55': 0.0
    '0.60': 0.0
    '0.65': 0.0
    '0.70': 0.0
    '0.75': 0.0
    '0.80': 0.0
    '0.85': 0.0
    '0.90': 0.0
    '0.95': 0.0
stop_threshold: 0.3
