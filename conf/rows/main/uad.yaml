# @package _global_
# Tab. 1 UAD (NoAvg and TemAvg rows): the experiment's model, no ego status
model:
  use_ego_status: false
