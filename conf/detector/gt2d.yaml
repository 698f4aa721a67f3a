# GT 2D boxes as ROIs (the paper's "GT boxes" ablation); score 1.0, label = class group
_target_: uad.labels.gt2d.GT2DBoxes
# keep boxes whose visible fraction (occlusion) is at least this
min_visible: 0.0
