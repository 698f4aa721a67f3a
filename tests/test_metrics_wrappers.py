"""PlanningMetrics / ObjectnessMetrics accumulation and the tables."""

import json
import math
import os
import subprocess
import sys
import textwrap

import pytest
import torch

from uad.metrics import (
    ObjectnessMetrics,
    PlanningMetrics,
    aggregate,
    collisions_uniad,
    command_table,
    l2_per_step,
    latex_table,
    plot_objectness_curves,
    protocol_table,
    protocol_tables,
)

# Shared by this process and the DDP workers: a small deterministic dataset with dyadic L2 values
# (3-4-5 offsets), partial futures, obstacles, boundaries and all three commands.
DATA_SRC = textwrap.dedent(
    """
    import torch

    def make_batches():
        g = torch.Generator().manual_seed(7)
        batches = []
        for size in (3, 1, 2, 4, 2):
            steps = torch.stack([torch.randint(-1, 2, (size, 6), generator=g),
                                 torch.randint(0, 9, (size, 6), generator=g)], -1)
            gt = torch.cumsum(steps.float() * 0.25, dim=1)
            offsets = torch.tensor([[0.0, 0.0], [0.75, 1.0], [1.5, -2.0], [0.0, 0.5]])
            pred = gt + offsets[torch.randint(0, 4, (size, 6), generator=g)]
            mask = torch.ones(size, 6)
            mask[torch.rand(size, generator=g) < 0.3, 4:] = 0.0
            occ = torch.zeros(size, 6, 200, 200, dtype=torch.bool)
            occ[:, :, 95:125, 103:108] = torch.rand(size, 6, 30, 5, generator=g) > 0.5
            boundary = torch.zeros(size, 1000, 1000, dtype=torch.bool)
            boundary[:, :, 515] = torch.rand(size, 1, generator=g) > 0.5
            batch = dict(gt_traj=gt, gt_traj_mask=mask, occupancy=occ, drivable_boundary=boundary,
                         command=torch.randint(0, 3, (size,), generator=g))
            probs = torch.rand(size, 90, generator=g)
            target = (probs + 0.4 * torch.rand(size, 90, generator=g) > 0.8).long()
            batches.append((pred, batch, probs, target))
        return batches
    """
)

WORKER_SRC = DATA_SRC + textwrap.dedent(
    """
    import json, sys
    import lightning
    from uad.metrics import ObjectnessMetrics, PlanningMetrics

    fabric = lightning.Fabric(accelerator="cpu", devices=2, strategy="ddp")
    fabric.launch()
    planning, objectness = PlanningMetrics(), ObjectnessMetrics()
    for pred, batch, probs, target in make_batches()[fabric.global_rank :: 2]:  # uneven split
        planning.update(pred, batch)
        objectness.update(probs, target, batch["command"])
    result = {**planning.compute(), **objectness.compute()}
    if fabric.global_rank == 0:
        with open(sys.argv[1], "w") as f:
            json.dump(result, f)
    # both ranks leave together and close the gloo group themselves: a rank that exits with the
    # group open can abort at interpreter teardown ("terminate called without an active exception")
    fabric.barrier()
    import torch.distributed
    torch.distributed.destroy_process_group()
    """
)


def _single_process() -> dict:
    ns: dict = {}
    exec(DATA_SRC, ns)
    planning, objectness = PlanningMetrics(), ObjectnessMetrics()
    for pred, batch, probs, target in ns["make_batches"]():
        planning.update(pred, batch)
        objectness.update(probs, target, batch["command"])
    return {**planning.compute(), **objectness.compute()}


def _same(a: float, b: float) -> bool:
    return (math.isnan(a) and math.isnan(b)) or a == b


def test_accumulation_is_split_invariant_and_matches_aggregate():
    ns: dict = {}
    exec(DATA_SRC, ns)
    batches = ns["make_batches"]()
    metric = PlanningMetrics()
    for pred, batch, _, _ in batches:
        metric.update(pred, batch)
    result = metric.compute()
    pred = torch.cat([b[0] for b in batches])
    full = {k: torch.cat([b[1][k] for b in batches]) for k in batches[0][1]}
    merged = PlanningMetrics()
    merged.update(pred, full)
    assert all(_same(result[k], v) for k, v in merged.compute().items())
    l2 = l2_per_step(pred, full["gt_traj"], full["gt_traj_mask"])
    cols = collisions_uniad(pred, full["gt_traj"], full["occupancy"])
    direct = aggregate(l2, cols, full["gt_traj_mask"], "temavg")
    assert all(_same(result[f"temavg/{k}"], v) for k, v in direct.items())
    assert result["noavg/n"] == 12 and 0 < result["temavg/n"] < 12
    per_command = sum(result[f"{c}/noavg/n"] for c in ("right", "left", "straight"))
    assert per_command == result["noavg/n"]
    assert result["noavg/col_avg"] > 0 and result["bevplanner/n_int"] == result["bevplanner/n"]
    metric.reset()
    with pytest.warns(UserWarning, match="before the ``update``"):
        assert math.isnan(metric.compute()["noavg/l2_1s"])


def test_update_names_a_missing_key():
    with pytest.raises(KeyError, match="no key 'occupancy'"):
        PlanningMetrics().update(
            torch.zeros(1, 6, 2), {"gt_traj": torch.zeros(1, 6, 2), "gt_traj_mask": torch.ones(1, 6)}
        )


@pytest.mark.slow
def test_ddp_two_processes_give_the_single_process_numbers(tmp_path):
    script = tmp_path / "worker.py"
    script.write_text(WORKER_SRC)
    out = tmp_path / "ddp.json"
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    proc = subprocess.run(
        [sys.executable, str(script), str(out)],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=180,
    )
    assert proc.returncode == 0, proc.stderr[-3000:]
    ddp = json.loads(out.read_text())
    single = _single_process()
    assert ddp.keys() == single.keys()
    planning = [k for k in single if "objectness" not in k]
    assert [k for k in planning if not _same(ddp[k], single[k])] == []  # exact: sums of sums
    for k in set(single) - set(planning):
        assert ddp[k] == pytest.approx(single[k], abs=1e-6, nan_ok=True)


def test_objectness_per_command_and_figure(tmp_path):
    metric = ObjectnessMetrics()
    target = torch.tensor([[1, 0, 1, 0], [0, 0, 1, 1]])
    probs = torch.tensor([[0.9, 0.1, 0.8, 0.3], [0.2, 0.6, 0.4, 0.7]])
    metric.update(probs, target, torch.tensor([2, 1]))
    out = metric.compute()
    assert out["straight/objectness/ap"] == pytest.approx(1.0) and out["straight/objectness/auroc"] == 1.0
    # left: scores 0.7 (pos), 0.6 (neg), 0.4 (pos), 0.2 (neg) -> AUROC 3/4, AP (1 + 2/3) / 2
    assert out["left/objectness/auroc"] == pytest.approx(0.75)
    assert out["left/objectness/ap"] == pytest.approx((1 + 2 / 3) / 2)
    assert math.isnan(out["right/objectness/ap"]) and out["right/objectness/n"] == 0
    assert out["objectness/n"] == 8 and out["objectness/positive_rate"] == 0.5
    path = tmp_path / "curves.png"
    plot_objectness_curves(metric.curves(), path, out)
    assert path.read_bytes()[:4] == b"\x89PNG"
    with pytest.raises(ValueError, match="probabilities in \\[0, 1\\]"):
        metric.update(probs * 3, target, torch.tensor([2, 1]))


def _rows():
    uad = {
        "noavg/l2_1s": 0.39,
        "noavg/l2_2s": 0.81,
        "noavg/l2_3s": 1.5,
        "noavg/l2_avg": 0.9,
        "noavg/n": 6019.0,
    }
    uad.update({"noavg/col_1s": 0.01, "noavg/col_2s": 0.12, "noavg/col_3s": 0.43, "noavg/col_avg": 0.19})
    uad.update({"straight/noavg/l2_avg": 0.84, "straight/noavg/col_avg": 0.17, "straight/noavg/n": 5309.0})
    base = {k: v * 2 for k, v in uad.items()}
    base["noavg/col_1s"] = float("nan")
    return {"UAD (ours)": uad, "Mean-trajectory baseline": base}


def test_tables_markdown_and_latex():
    rows = _rows()
    md = protocol_table(rows, "uniad")
    lines = md.splitlines()
    assert lines[0].startswith("| Method | L2 (m) 1s") and "Intersection" not in lines[0]
    assert lines[2] == "| UAD (ours) | 0.39 | 0.81 | 1.50 | 0.90 | 0.01 | 0.12 | 0.43 | 0.19 |"
    assert lines[3].split(" | ")[5] == "-"  # NaN collision prints as "-"
    assert "6019 samples" in protocol_tables(rows, protocols=("uniad",))
    tab7 = command_table(rows)
    assert (
        "go straight (5309 samples) Avg. L2 (m)" in tab7
        and "| UAD (ours) | 0.84 | 0.17 | - | - | - | - | 0.90 | 0.19 |" in tab7
    )
    tex = latex_table(rows, caption="Ablation", label="tab:abl")
    assert r"\toprule" in tex and r"\textbf{0.39}" in tex and r"Collision (\%)" in tex
    assert "Mean-trajectory baseline & 0.78 & 1.62" in tex
