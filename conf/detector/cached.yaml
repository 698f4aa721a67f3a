# Reads the ROI cache written by scripts/pseudo_labels.py (raw detector output; filters apply after)
_target_: uad.labels.cached.CachedRois
# the pseudo_labels.py cache_dir
cache_dir: ${paths.data_dir}/cache/roi/nuscenes-grounding_dino
# expected cache version (printed by pseudo_labels.py); null accepts whatever the cache holds
version: null
