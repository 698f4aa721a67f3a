# @package _global_
# Tab. 6 row 2: with the angular design (UAD)
model:
  angular: true
