stop_release:
  hold_ticks: 20
  creep_ticks: 4
checkpoint: last.ckpt
calibration:
  share: 0.05
  batches: 80
  split: val
  early_cut_shares:
    '0.05': 0.425
    '0.10': 0.3375
    '0.15': 0.2625
    '0.20': 0.225
    '0.25': 0.2062
    '0.30': 0.15
    '0.35': 0.1125
    '0.40': 0.0812
    '0.45': 0.0375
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
stop_threshold: 0.4
