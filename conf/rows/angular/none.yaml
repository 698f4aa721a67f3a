# @package _global_
# Tab. 6 row 1: without the angular design (BEV cells act as sectors)
model:
  angular: false
