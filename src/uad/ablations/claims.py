"""The paper's claims about each ablation table, read from its text, each as a comparison of two rows.

Every claim names the rows, the metric (NoAvg Avg L2 / Avg collision, or one horizon) and the sign
the paper's numbers have (-1: the first row is lower). `scripts/make_tables.py` decides each one from
the paired difference and its 95 % bootstrap interval (`uad.ablations.verdicts`). Claims that do
not compare two rows on the same samples (Tab. 7's "every method does better going straight than
turning" compares commands within a row) are left out. A "brings no gain" claim (Tab. 8) is written
with the sign of the paper's numbers (the head row is worse), so it reads "reproduced" only when the
head makes things significantly worse, "contradicted" when it significantly helps.
"""

from __future__ import annotations

from uad.ablations.spec import Claim

CLAIMS: dict[str, tuple[Claim, ...]] = {
    "losses": (
        Claim("L_spat lowers Avg L2 against imitation only (1.00 vs 3.18 m)", "spat", "imi", "l2"),
        Claim("L_spat lowers Avg collision against imitation only (0.71 vs 2.43 %)", "spat", "imi", "col"),
        Claim("L_drm lowers Avg L2 against imitation only (1.20 vs 3.18 m)", "drm", "imi", "l2"),
        Claim("L_dir lowers Avg L2 against imitation only (1.60 vs 3.18 m)", "dir", "imi", "l2"),
        Claim("L_cons lowers Avg L2 against imitation only (1.41 vs 3.18 m)", "cons", "imi", "l2"),
        Claim(
            "All five terms (UAD) lower Avg L2 against imitation only (0.90 vs 3.18 m)", "all", "imi", "l2"
        ),
        Claim(
            "All five terms lower Avg collision against imitation only (0.19 vs 2.43 %)", "all", "imi", "col"
        ),
        Claim(
            "All five terms beat the best single term, L_spat, on Avg L2 (0.90 vs 1.00 m)",
            "all",
            "spat",
            "l2",
        ),
    ),
    "dreaming": (
        Claim("Circular update lowers Avg L2 against neither (1.12 vs 1.82 m)", "circular", "none", "l2"),
        Claim("Dreaming loss lowers Avg L2 against neither (1.04 vs 1.82 m)", "dreaming_loss", "none", "l2"),
        Claim("Both beat circular update alone on Avg L2 (0.90 vs 1.12 m)", "both", "circular", "l2"),
        Claim("Both beat the dreaming loss alone on Avg L2 (0.90 vs 1.04 m)", "both", "dreaming_loss", "l2"),
        Claim("Both lower Avg collision against neither (0.19 vs 1.00 %)", "both", "none", "col"),
    ),
    "direction": (
        Claim("Directional augmentation lowers Avg L2 (0.92 vs 0.97 m)", "augment", "none", "l2"),
        Claim("Directional augmentation lowers the 3 s L2 (1.53 vs 1.61 m)", "augment", "none", "l2_3s"),
        Claim(
            "Directional consistency lowers Avg collision on top of the augmentation (0.19 vs 0.32 %)",
            "augment_consistency",
            "augment",
            "col",
        ),
    ),
    "angular": (
        Claim("The angular design lowers Avg L2 (0.90 vs 1.37 m)", "angular", "none", "l2"),
        Claim("The angular design lowers Avg collision (0.19 vs 1.37 %)", "angular", "none", "col"),
    ),
    "scenes": (
        Claim(
            "Direction-aware learning lowers Avg collision on turn-left samples (0.22 vs 0.43 %)",
            "uad",
            "uad_star",
            "col",
            command="left",
        ),
        Claim(
            "Direction-aware learning lowers Avg collision on turn-right samples (0.33 vs 0.65 %)",
            "uad",
            "uad_star",
            "col",
            command="right",
        ),
    ),
    "detection_head": (
        Claim(
            "The 3D detection head brings no L2 gain: Avg L2 is higher with it (0.93 vs 0.90 m)",
            "head",
            "none",
            "l2",
            +1,
        ),
        Claim(
            "The 3D detection head brings no collision gain: Avg collision is higher with it (0.25 vs 0.19 %)",
            "head",
            "none",
            "col",
            +1,
        ),
    ),
    "partition_angle": (
        Claim("θ = 1° gives a lower Avg L2 than θ = 4° (0.85 vs 0.90 m)", "theta_1", "theta_4", "l2"),
        Claim("L2 grows with the angle: θ = 4° below θ = 30° (0.90 vs 1.08 m)", "theta_4", "theta_30", "l2"),
        Claim("θ = 4° gives a lower Avg collision than θ = 1° (0.19 vs 0.32 %)", "theta_4", "theta_1", "col"),
        Claim(
            "A large angle degrades safety: θ = 4° below θ = 30° on Avg collision (0.19 vs 0.32 %)",
            "theta_4",
            "theta_30",
            "col",
        ),
    ),
    "delta": (
        Claim(
            "δ = 0.5 m gives a lower Avg L2 than δ = 1.2 m (0.86 vs 0.90 m)", "delta_0_5", "delta_1_2", "l2"
        ),
        Claim("L2 grows with δ: δ = 0.5 m below δ = 2.0 m (0.86 vs 0.93 m)", "delta_0_5", "delta_2_0", "l2"),
        Claim(
            "Collision benefits from a larger δ: δ = 2.0 m below δ = 0.5 m (0.19 vs 0.31 %)",
            "delta_2_0",
            "delta_0_5",
            "col",
        ),
    ),
    "gt_boxes": (
        Claim("GT boxes lower Avg L2 with ResNet-50 (0.96 vs 0.99 m)", "r50_gt", "r50_pseudo", "l2"),
        Claim("GT boxes lower Avg L2 with ResNet-101 (0.84 vs 0.90 m)", "r101_gt", "r101_pseudo", "l2"),
        Claim("GT boxes lower Avg collision with ResNet-50 (0.35 vs 0.38 %)", "r50_gt", "r50_pseudo", "col"),
        Claim(
            "GT boxes lower Avg collision with ResNet-101 (0.18 vs 0.19 %)", "r101_gt", "r101_pseudo", "col"
        ),
    ),
    "roi": (
        Claim(
            "Adding the prompt 'pedestrian' lowers Avg L2 (1.03 vs 1.07 m)",
            "vehicle_pedestrian",
            "vehicle",
            "l2",
        ),
        Claim(
            "Adding the prompt 'barrier' lowers Avg L2 (0.97 vs 1.03 m)",
            "all_prompts",
            "vehicle_pedestrian",
            "l2",
        ),
        Claim("The rule filter lowers Avg L2 (0.90 vs 0.97 m)", "rule_filter", "all_prompts", "l2"),
        Claim("The rule filter lowers Avg collision (0.19 vs 0.29 %)", "rule_filter", "all_prompts", "col"),
        Claim(
            "Confidence 0.30 lowers Avg L2 against 0.35 (0.89 vs 0.90 m)", "conf_0_30", "rule_filter", "l2"
        ),
        Claim(
            "Confidence 0.30 raises Avg collision against 0.35 (0.24 vs 0.19 %)",
            "conf_0_30",
            "rule_filter",
            "col",
            +1,
        ),
        Claim(
            "Confidence 0.40 raises Avg L2 against 0.35 (0.98 vs 0.90 m)",
            "conf_0_40",
            "rule_filter",
            "l2",
            +1,
        ),
        Claim(
            "Confidence 0.40 lowers Avg collision against 0.35 (0.17 vs 0.19 %)",
            "conf_0_40",
            "rule_filter",
            "col",
        ),
    ),
}
