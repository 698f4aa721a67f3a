# @package _global_
# ROI table row 4: threshold 0.35, prompts [vehicle, pedestrian, barrier], rule filter true
labels:
  conf_threshold: 0.35
  prompts: [vehicle, pedestrian, barrier]
  rule_filter: true
