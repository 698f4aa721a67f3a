# The expert on 12 town seeds no route set or data split uses (10 routes of 250 m each), one closed_loop.py
# multirun (docs/closed_loop.md, The expert on unseen towns).
# python scripts/records_table.py docs/results/records/expert_sweep.yaml
pooled: true
rows:
  - name: "Expert, town seed 8001"
    record: docs/results/records/closed_loop/expert_sweep_8001.json
    agent: expert
  - name: "Expert, town seed 8002"
    record: docs/results/records/closed_loop/expert_sweep_8002.json
    agent: expert
  - name: "Expert, town seed 8003"
    record: docs/results/records/closed_loop/expert_sweep_8003.json
    agent: expert
  - name: "Expert, town seed 8004"
    record: docs/results/records/closed_loop/expert_sweep_8004.json
    agent: expert
  - name: "Expert, town seed 8005"
    record: docs/results/records/closed_loop/expert_sweep_8005.json
    agent: expert
  - name: "Expert, town seed 8006"
    record: docs/results/records/closed_loop/expert_sweep_8006.json
    agent: expert
  - name: "Expert, town seed 8007"
    record: docs/results/records/closed_loop/expert_sweep_8007.json
    agent: expert
  - name: "Expert, town seed 8008"
    record: docs/results/records/closed_loop/expert_sweep_8008.json
    agent: expert
  - name: "Expert, town seed 8009"
    record: docs/results/records/closed_loop/expert_sweep_8009.json
    agent: expert
  - name: "Expert, town seed 8010"
    record: docs/results/records/closed_loop/expert_sweep_8010.json
    agent: expert
  - name: "Expert, town seed 8011"
    record: docs/results/records/closed_loop/expert_sweep_8011.json
    agent: expert
  - name: "Expert, town seed 8012"
    record: docs/results/records/closed_loop/expert_sweep_8012.json
    agent: expert
