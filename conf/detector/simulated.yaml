# GT 2D boxes degraded like an open-set detector (synthetic town; see uad/labels/simulated.py)
_target_: uad.labels.simulated.SimulatedDetector
# mixed with the sample token into the per-sample generator
seed: 0
# detection probability of a fully visible, large object
max_recall: 0.95
# miss probability grows with occlusion: p ~ visible ** occlusion_power
occlusion_power: 1.0
# smallness scale: p ~ 1 - exp(-sqrt(area) / image_height / small_size)
small_size: 0.08
# std of each box edge as a fraction of the box width / height
jitter: 0.06
# score of a detected object = score_low + (score_high - score_low) * quality + noise
score_low: 0.15
score_high: 0.65
# std of the score noise
score_noise: 0.1
# mean number of false positives per camera (Poisson)
fp_per_camera: 1.0
# false-positive scores: fp_score_min + (fp_score_max - fp_score_min) * u ** fp_score_power
fp_score_min: 0.05
fp_score_max: 0.5
fp_score_power: 2.5
