# @package _global_
# ROI table row 2: threshold 0.35, prompts [vehicle, pedestrian], rule filter false
labels:
  conf_threshold: 0.35
  prompts: [vehicle, pedestrian]
  rule_filter: false
