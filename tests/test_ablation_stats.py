"""make_tables' statistics on hand-made job dirs: mean ± std over seeds, paired differences with their
bootstrap interval against a direct computation, and the claims' verdicts."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from uad.ablations.cli import main
from uad.ablations.paired import Paired, paired_difference
from uad.ablations.seeds import MeanStd
from uad.ablations.verdicts import CONTRADICTED, INCONCLUSIVE, NOT_MEASURED, REPRODUCED, verdict
from uad.metrics import per_sample as ps
from uad.open_loop import MODEL_ROW

T = 6
TOKENS = [f"town-val-0000-{i:02d}" for i in range(40)]


def _row_metrics(l2: float, col: float) -> dict:
    return {f"noavg/{q}_{s}": v for q, v in (("l2", l2), ("col", col)) for s in ("1s", "2s", "3s", "avg")}


def _job(root: Path, num: int, table: str, row: str, seed: int, l2: np.ndarray, col=None, drm=None) -> None:
    """A finished job: per-sample L2 [S] at every step (so the sample's Avg L2 is that value), its
    metrics.json (the means) and optionally train_terms.json."""
    job = root / str(num)
    (job / ".hydra").mkdir(parents=True)
    (job / ".hydra" / "overrides.yaml").write_text(yaml.safe_dump([f"+rows/{table}={row}", f"seed={seed}"]))
    col = np.zeros((len(l2), T), bool) if col is None else col
    record = {"l2": np.repeat(l2[:, None], T, 1).astype(np.float32), "col": col}
    data = {"token": np.array(TOKENS[: len(l2)]), "command": np.full(len(l2), 2, np.int8)}
    data.update(braking=np.full(len(l2), -1, np.int8), ground_truth=np.ones(len(l2), np.int8))
    data["rows"] = {ps.MODEL: record}
    data["command"][:10] = 1  # ten left turns
    ps.save(data, job / "per_sample.npz")
    means = _row_metrics(
        float(ps.sample_values(record, "l2").mean()), float(ps.sample_values(record, "col").mean())
    )
    (job / "metrics.json").write_text(json.dumps({"rows": {MODEL_ROW: means}, "model_row": MODEL_ROW}))
    if drm is not None:
        (job / "train_terms.json").write_text(
            json.dumps({"last_n": 50, "steps": 100, "mean_last_n": {"drm": drm}})
        )


def _lines(md: str) -> dict:
    return {ln.split("|")[1].strip(): ln for ln in md.splitlines() if ln.startswith("| ") and "---" not in ln}


def test_paired_difference_and_interval_against_a_direct_computation():
    rng = np.random.default_rng(5)
    tokens = np.array([f"t{i}" for i in range(400)])
    ref = {s: (tokens, rng.normal(2.0, 1.0, 400)) for s in (1, 2)}
    noise = {s: rng.normal(0.0, 0.3, 400) for s in (1, 2)}
    known = {s: noise[s] - noise[s].mean() - 0.1 for s in (1, 2)}  # per-sample differences, both seeds -0.1
    row = {s: (tokens[::-1], (v + known[s])[::-1]) for s, (_, v) in ref.items()}  # another order
    row[3] = (tokens, ref[1][1])  # a seed the reference did not run: ignored
    paired = paired_difference(row, ref, n_boot=4000, rng_seed=0)
    assert paired.mean == pytest.approx(-0.1, abs=1e-12) and paired.seeds == (1, 2) and paired.samples == 400
    assert paired.per_seed == pytest.approx((-0.1, -0.1), abs=1e-12)
    assert paired.per_seed_cell() == "-0.10, -0.10"
    # seeds that agree: only the samples spread; the mean of two draws of 400-sample means: +- 1.96 se
    se = math.sqrt(np.mean([known[s].var() / 400 for s in (1, 2)]) / 2)
    assert paired.low == pytest.approx(-0.1 - 1.96 * se, abs=0.15 * se)
    assert paired.high == pytest.approx(-0.1 + 1.96 * se, abs=0.15 * se)
    # fixed RNG: the same interval again; the reverse comparison mirrors it exactly
    assert paired_difference(row, ref, n_boot=4000, rng_seed=0) == paired
    back = paired_difference(ref, row, n_boot=4000, rng_seed=0)
    assert (back.mean, back.low, back.high) == pytest.approx((-paired.mean, -paired.high, -paired.low))
    # one seed: its samples alone, mean +- 1.96 sd / sqrt(n)
    one = paired_difference({1: row[1]}, ref, n_boot=4000, rng_seed=0)
    se1 = known[1].std() / 20
    assert one.low == pytest.approx(-0.1 - 1.96 * se1, abs=0.15 * se1)
    assert one.high == pytest.approx(-0.1 + 1.96 * se1, abs=0.15 * se1)
    # a constant difference has a zero-width interval; samples missing from one run are left out
    shifted = {1: (tokens[:300], ref[1][1][:300] + 0.25)}
    const = paired_difference(shifted, ref)
    assert const.samples == 300 and const.low == pytest.approx(0.25) and const.high == pytest.approx(0.25)
    assert paired_difference({7: ref[1]}, ref) is None  # no seed in common


def test_the_interval_resamples_seeds():
    """Three seeds, each a constant difference (-0.3, -0.1, +0.1 m on every sample): a replicate is the
    mean of three seeds drawn with replacement, and each seed is drawn three times over in 1 replicate
    of 27 (3.7 % > 2.5 %), so the 95 % interval spans exactly the extreme seeds: -0.3 to +0.1, across 0,
    although two of the three seeds and the mean (-0.1) say the row is better."""
    tokens = np.array([f"t{i}" for i in range(50)])
    ref = {s: (tokens, np.full(50, 2.0)) for s in (1, 2, 3)}
    row = {s: (tokens, np.full(50, 2.0 + d)) for s, d in zip((1, 2, 3), (-0.3, -0.1, 0.1))}
    paired = paired_difference(row, ref, n_boot=4000, rng_seed=0)
    assert paired.mean == pytest.approx(-0.1) and paired.per_seed == pytest.approx((-0.3, -0.1, 0.1))
    assert (paired.low, paired.high) == pytest.approx((-0.3, 0.1))
    assert verdict(paired, -1) == INCONCLUSIVE
    # the same three seeds all at -0.1: the seed level adds nothing, the interval is the point
    agree = paired_difference({s: (tokens, np.full(50, 1.9)) for s in (1, 2, 3)}, ref)
    assert (agree.low, agree.high) == pytest.approx((-0.1, -0.1)) and verdict(agree, -1) == REPRODUCED


def test_verdicts_from_the_interval_alone():
    assert verdict(Paired(-0.3, -0.5, -0.1, (1,), 10), -1) == REPRODUCED
    assert verdict(Paired(-0.3, -0.5, -0.1, (1,), 10), +1) == CONTRADICTED
    assert verdict(Paired(0.3, 0.1, 0.5, (1,), 10), -1) == CONTRADICTED
    assert verdict(Paired(0.3, 0.1, 0.5, (1,), 10), +1) == REPRODUCED
    assert verdict(Paired(-0.1, -0.5, 0.2, (1,), 10), -1) == INCONCLUSIVE
    assert verdict(Paired(0.0, 0.0, 0.0, (1,), 10), -1) == INCONCLUSIVE  # no difference at all
    assert verdict(None, -1) == NOT_MEASURED


def test_seeds_collect_into_mean_std_cells_paired_rows_and_claims(tmp_path):
    """Tab. 4 from hand-made jobs: two seeds per row; circular beats none by 0.5 m on every sample,
    the dreaming loss is 0.5 m worse than none, both equals circular up to noise; L_drm per row."""
    rng = np.random.default_rng(0)
    base = {s: rng.uniform(1.0, 3.0, 40) for s in (1, 2)}
    noise = {s: rng.normal(0, 0.05, 40) for s in (1, 2)}
    col = np.zeros((40, T), bool)
    col[:4, 1] = True  # 'none' collides on four samples at 1 s: Avg col 4 / 40 / 3 = 3.33 %
    num = 0
    for seed in (1, 2):
        for row, l2, c, drm in (
            ("none", base[seed], col, None),
            ("circular", base[seed] - 0.5, None, None),
            ("dreaming_loss", base[seed] + 0.5, None, 2e-4 * seed),
            ("both", base[seed] - 0.5 + noise[seed], None, 1e-3 * seed),
        ):
            _job(tmp_path, num, "dreaming", row, seed, l2, c, drm)
            num += 1
    md = main([str(tmp_path), "--bootstrap", "500"]).read_text()
    lines = _lines(md)
    cell = MeanStd([base[1].mean(), base[2].mean()])
    assert f"| {cell:.2f} ± {cell.std:.2f} |" in lines["1"]  # the Avg L2 cell of 'none' over two seeds
    assert lines["1"].rstrip().endswith("| 2 | - |")  # two seeds; no train_terms.json
    assert lines["3"].rstrip().endswith("| 2 | 3.00e-04 ± 1.4e-04 |")  # L_drm over the seeds
    # paired differences against the reference row 'both'
    circular = lines["2 (circular)"].split("|")
    assert circular[2].strip() == "2" and circular[3].strip() == "40"
    d = -np.mean([noise[1].mean(), noise[2].mean()])  # circular - both, sample by sample
    assert float(circular[4].split()[0]) == pytest.approx(d, abs=0.006)
    assert lines["1 (none)"].split("|")[5].strip().startswith("+3.33 [+")  # collision: none - both
    verdicts = {ln.split("|")[2].strip(): ln.split("|")[-2].strip() for ln in md.splitlines() if "**" in ln}
    assert verdicts == {
        "2 (circular) vs 1 (none)": f"**{REPRODUCED}**",
        "3 (dreaming_loss) vs 1 (none)": f"**{CONTRADICTED}**",
        "4 (both) vs 2 (circular)": f"**{INCONCLUSIVE}**",
        "4 (both) vs 3 (dreaming_loss)": f"**{REPRODUCED}**",
        "4 (both) vs 1 (none)": f"**{REPRODUCED}**",  # collision: 0 vs 3.33 %
    }
    assert "two-level percentile bootstrap" in md and "(500 replicates, numpy RNG seed 0;" in md


def test_a_failed_seed_is_counted_and_a_missing_reference_leaves_claims_unmeasured(tmp_path):
    _job(tmp_path, 0, "losses", "imi", 1, np.full(40, 2.0))
    _job(tmp_path, 1, "losses", "imi", 2, np.full(40, 3.0))
    failed = tmp_path / "2" / ".hydra"
    failed.mkdir(parents=True)
    (failed / "overrides.yaml").write_text(yaml.safe_dump(["+rows/losses=imi", "seed=3"]))
    _job(tmp_path, 3, "losses", "spat", 1, np.full(40, 1.0))
    md = main([str(tmp_path), "--bootstrap", "200"]).read_text()
    lines = _lines(md)
    assert "| 2.50 ± 0.71 |" in lines["1"] and "| 2/3 |" in lines["1"]  # seed 3 failed
    assert "| 1.00 |" in lines["2"]  # one seed: the plain value
    verdicts = [ln.split("|")[-2].strip() for ln in md.splitlines() if "**" in ln]
    assert verdicts[2:] == [f"**{NOT_MEASURED}**"] * 6  # every claim but the two spat-vs-imi ones
    spat = next(ln for ln in md.splitlines() if ln.startswith("| L_spat lowers Avg L2"))
    assert "-1.00 [-1.00, -1.00]" in spat and REPRODUCED in spat  # seed 1 only: both rows ran it
