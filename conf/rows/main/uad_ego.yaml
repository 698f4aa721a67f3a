# @package _global_
# Tab. 1 UAD (diamond row): ego status in the planning head
model:
  use_ego_status: true
