"""Sector recall and precision of the pretext labels Y_obj on a split (DESIGN.md §5; issue #3).

    python scripts/label_quality.py data=synthetic split=val limit=40 [misses=true]

For every source in `sources` (gt2d, simulated) and every confidence threshold (gt2d once: its
scores are 1), with and without the rule filter, it builds M and Y_obj through `PretextLabeler`
and compares Y_obj with the sectors reached by visible GT objects in the BEV range
(`uad.labels.quality`). Prints a Markdown table; with `misses=true` also why gt2d without the rule
filter (perfect boxes) misses the sectors it misses (`uad.labels.quality.miss_causes`).
"""

from __future__ import annotations

import time

import hydra
import torch
from hydra.utils import instantiate
from omegaconf import DictConfig
from rich.progress import track

from uad.geometry import BevGrid, SectorPartition
from uad.labels import PretextLabeler, sector_labels
from uad.labels.quality import MISS_CAUSES, SectorCounts, gt_sectors, miss_causes


def run(cfg: DictConfig) -> str:
    dataset = instantiate(cfg.data.dataset)(split=cfg.split, labeler=None)
    partition = SectorPartition(BevGrid(int(cfg.bev_size), float(cfg.half_range)), float(cfg.theta))
    labelers = {}
    for name, node in cfg.sources.items():
        source = instantiate(node)
        thresholds = [None] if name == "gt2d" else list(cfg.thresholds)
        for threshold in thresholds:
            for rule in (True, False):
                labelers[(name, threshold, rule)] = PretextLabeler(
                    source,
                    conf_threshold=threshold,
                    prompts=list(cfg.prompts),
                    rule_filter=rule,
                    bev_size=cfg.bev_size,
                    half_range=cfg.half_range,
                    pillar_heights=list(cfg.pillar_heights),
                )
    counts = {key: SectorCounts() for key in labelers}
    perfect = ("gt2d", None, False) if cfg.misses and "gt2d" in cfg.sources else None
    misses = dict.fromkeys((*MISS_CAUSES, "next to a label"), 0)
    rois = dict.fromkeys(labelers, 0)
    total = len(dataset) if cfg.limit is None else min(int(cfg.limit), len(dataset))
    # `limit` samples spread evenly over the split (every scene, not the first frames of one)
    indices = torch.linspace(0, len(dataset) - 1, total).round().long().tolist()
    start, positives = time.perf_counter(), 0
    for index in track(indices, description=f"{cfg.split}: label quality"):
        sample = dataset[index]
        target = gt_sectors(sample, partition, float(cfg.min_visible))
        positives += int(target.sum())
        for key, labeler in labelers.items():
            out = labeler(sample)
            rois[key] += len(out["rois"]["score"])
            predicted = sector_labels(out["bev_mask"], partition) > 0
            counts[key].add(predicted, target)
            if key == perfect:
                found = miss_causes(
                    sample, out["rois"], partition, labeler.pillar_heights, predicted, target, cfg.min_visible
                )
                misses = {cause: misses[cause] + n for cause, n in found.items()}
    lines = [
        f"Label quality, {cfg.split} split, {total} samples, BEV {cfg.bev_size}x{cfg.bev_size} "
        f"(R = {cfg.half_range} m), theta = {cfg.theta} deg, {positives / max(total, 1):.1f} GT-positive "
        f"sectors per sample ({time.perf_counter() - start:.0f} s)",
        "",
        "| source | conf. thresh | rule filter | ROIs / sample | sector recall | sector precision | precision (+-1 sector) |",
        "|---|---|---|---|---|---|---|",
    ]
    for (name, threshold, rule), c in counts.items():
        thresh = "-" if threshold is None else f"{threshold:.2f}"
        lines.append(
            f"| {name} | {thresh} | {'yes' if rule else 'no'} | {rois[(name, threshold, rule)] / max(total, 1):.1f} "
            f"| {c.recall:.3f} | {c.precision:.3f} | {c.precision_tolerant:.3f} |"
        )
    if perfect is not None:
        missed = counts[perfect].fn
        lines += [
            "",
            f"Why gt2d without the rule filter misses {missed} of {missed + counts[perfect].tp} GT-positive "
            f"sectors ({misses['next to a label']} of them next to a labelled sector):",
            "",
            "| cause | missed sectors | share |",
            "|---|---|---|",
        ]
        lines += [f"| {c} | {misses[c]} | {misses[c] / max(missed, 1):.2f} |" for c in MISS_CAUSES]
    table = "\n".join(lines)
    print(table)
    return table


@hydra.main(version_base="1.3", config_path="../conf", config_name="label_quality")
def main(cfg: DictConfig) -> None:
    run(cfg)


if __name__ == "__main__":
    main()
