# Linear warm-up then cosine annealing per optimiser step (UniAD: 500 warm-up iterations from 1/3 lr).
_target_: uad.optim.warmup_cosine
_partial_: true
warmup_steps: 500
warmup_ratio: 0.333
# final lr as a fraction of the peak (UniAD: min_lr_ratio 1e-3)
min_lr_ratio: 1.0e-3
# optimiser steps the warm-up + cosine spans; null = the whole fit (a fit shorter than this stops early)
total_steps: null
