stop_release:
  hold_ticks: 20
  creep_ticks: 4
checkpoint: last.ckpt
calibration:
  share: 0.05
  batches: 80
  split: val
  early_cut_shares:
    '0.05': 0.4
    '0.10': 0.2812
    '0.15': 0.2313
    '0.20': 0.175
    '0.25': 0.125
    '0.30': 0.0938
    '0.35': 0.0625
    '0.40': 0.05
    '0.45': 0.0312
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
