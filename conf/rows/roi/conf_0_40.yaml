# @package _global_
# ROI table row 6: threshold 0.4, prompts [vehicle, pedestrian, barrier], rule filter true
labels:
  conf_threshold: 0.4
  prompts: [vehicle, pedestrian, barrier]
  rule_filter: true
