# Pretext labels: filtered 2D ROIs and the BEV object mask M (paper defaults; DESIGN.md §5)
_target_: uad.labels.PretextLabeler
# the ROI source (config group detector/)
roi_source: ${detector}
# keep ROIs with score >= this (paper: 0.35; ablation 0.30 / 0.40)
conf_threshold: 0.35
# class groups to keep (paper ablation: [vehicle] / [vehicle, pedestrian] / all three)
prompts: [vehicle, pedestrian, barrier]
# drop ROIs wider than half the image width or taller than half its height
rule_filter: true
# M's grid equals the model's BEV grid
bev_size: ${model.bev_size}
half_range: ${model.half_range}
# heights (m, planning frame z; the LiDAR is 1.84 m above the ground) of each cell's pillar points;
# reaching down to 0.34 m above the ground catches cones and barriers (synthetic val: gt2d sector
# recall 0.954 vs 0.945 for [-1, 0, 1, 2, 3] at 50x50, same cost)
pillar_heights: [-1.5, -0.5, 0.5, 1.5, 2.5]
