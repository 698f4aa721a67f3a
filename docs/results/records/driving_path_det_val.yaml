# Diagnostic, not a recipe (it reads 3D labels): experiment=driving_path with the 3D detection head on F_b
# (+rows/detection_head=head, trained on gt_boxes_3d) and a leaky planner head, seed 1, trained 2026-12-24 on the
# 2-core AMD EPYC (cpu family 26, model 2), on routes=val beside experiment=driving_path seed 1 of the same host.
# python scripts/records_table.py docs/results/records/driving_path_det_val.yaml
rows:
  - name: "UAD, driving_path + 3D detection head on F_b, leaky head"
    agent: uad
    records: [docs/results/records/closed_loop/driving_path_det_seed1_val.json]
  - name: "UAD, driving_path"
    agent: uad
    records: [docs/results/records/closed_loop/driving_path_seed1_val.json]
compare:
  - {a: "UAD, driving_path + 3D detection head on F_b, leaky head", b: "UAD, driving_path"}
