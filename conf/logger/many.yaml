defaults:
  - tensorboard
  - csv
  - wandb
