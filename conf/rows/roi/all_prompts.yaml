# @package _global_
# ROI table row 3: threshold 0.35, prompts [vehicle, pedestrian, barrier], rule filter false
labels:
  conf_threshold: 0.35
  prompts: [vehicle, pedestrian, barrier]
  rule_filter: false
