# On-policy aggregation with the town's expert (docs/closed_loop.md, uad.closed_loop.aggregation):
#   python scripts/aggregate.py [recipe=driving] [aggregation.rounds=2] [init_ckpt=<run dir or ckpt>]
# Round 0 fits `recipe` (or starts from init_ckpt); each round drives the latest checkpoint on
# training-town routes with the expert as teacher, adds the labelled ticks and fine-tunes; the val
# route set is driven after every round. Writes <run dir>/aggregation.{md,json}, rounds/, round_<r>/.
defaults:
  - _self_
  - paths: default
  - hydra: default
  - optional local: default

task_name: aggregate
recipe: driving             # the experiment (conf/experiment/) every fit trains
run_name: ${recipe}
train_overrides: []         # more train.py overrides of every fit
finetune_overrides:         # added to the rounds' fine-tuning fits
  - optimizer.lr=1.0e-3
  - scheduler.warmup_steps=20
init_ckpt: null             # skip round 0's fit: start from this checkpoint or run dir
val_routes: val             # a route set of conf/closed_loop.yaml, driven after every round
closed_loop_overrides: []   # dotlist overrides of conf/closed_loop.yaml for the val drives (e.g. sim.*)
aggregation:                # uad.closed_loop.aggregation.AggregationConfig
  rounds: 2
  routes_per_round: 12      # training routes driven per round
  route_length: 150.0       # m
  town_seed: 1001           # a training town seed (the train split's)
  first_index: 3000         # scene indices of round r start at first_index + (r - 1) * index_stride
  index_stride: 1000
  mix: [0.5, 0.25]          # per round: share of ticks the expert drives (DAgger's beta)
  finetune_steps: 600       # optimiser steps per round, from the previous round's weights
  round_share: 0.3          # share of the fine-tuning draws from the rounds (null: uniform over all samples)
  takeover_distance: 2.0    # m from the route beyond which the expert drives
  workers: 2                # routes driven in parallel processes (the same drives as 1)
  crossers: null            # extra walkers crossing each round's routes (null: the round-0 run's data.dataset.recovery.crossers)
