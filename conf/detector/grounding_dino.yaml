# GroundingDINO (HF transformers) prompted with the class-group words; run once by scripts/pseudo_labels.py
_target_: uad.labels.grounding_dino.GroundingDinoRois
# local directory (save_pretrained layout) or a hub name already in the local HF cache
model: IDEA-Research/grounding-dino-tiny
# prompt words -> "vehicle . pedestrian . barrier ."; each must be a class group
prompts: [vehicle, pedestrian, barrier]
# score floor of what is returned / cached (the labeler's conf_threshold filters later)
min_score: 0.2
# at most this many boxes per camera image
max_detections: 100
# auto = cuda when available, else cpu (online use; scripts/pseudo_labels.py follows its trainer's devices)
device: auto
# autocast dtype: auto (bfloat16 on a CUDA GPU that has it, else float32) | float32 | bfloat16 | float16;
# part of the cache version (a bf16 and a float32 pass are two caches)
dtype: auto
# never download weights
local_files_only: true
