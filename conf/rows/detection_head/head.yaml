# @package _global_
# Tab. 8 row 2: + a 3D detection head on F_b, trained with the GT 3D boxes (gt_boxes_3d: 3D labels)
model:
  detection_head: {enabled: true}
