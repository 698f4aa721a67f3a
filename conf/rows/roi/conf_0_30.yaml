# @package _global_
# ROI table row 5: threshold 0.3, prompts [vehicle, pedestrian, barrier], rule filter true
labels:
  conf_threshold: 0.3
  prompts: [vehicle, pedestrian, barrier]
  rule_filter: true
