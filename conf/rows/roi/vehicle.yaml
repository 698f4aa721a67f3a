# @package _global_
# ROI table row 1: threshold 0.35, prompts [vehicle], rule filter false
labels:
  conf_threshold: 0.35
  prompts: [vehicle]
  rule_filter: false
