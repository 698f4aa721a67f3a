"""The paper's ablation tables as data: which sweep job is which row, what the row sets, which row is the
full method (`reference`) and what the paper claims about the table (`uad.ablations.claims`)."""

from __future__ import annotations

from uad.ablations import rows
from uad.ablations.claims import CLAIMS
from uad.ablations.spec import NO, ROTATIONS, YES, Row, Table

TABLES: dict[str, Table] = {
    t.name: t
    for t in (
        Table(
            "main",
            "Open-loop planning in nuScenes (Tab. 1, our rows); ‡ TemAvg, ⋄ ego status + BEV-Planner collision",
            "tab:sota",
            (
                Row(
                    "uad_tiny",
                    "UAD-Tiny (Ours)",
                    ("None",),
                    {**rows.TINY, "model.encoder.layers": 3},
                    {"model": "uad_tiny"},
                ),
                Row("uad", "UAD (Ours)", ("None",), {"model.use_ego_status": False}),
                Row("uad_ego", "UAD‡⋄ (Ours)", ("None",), {"model.use_ego_status": True}),
            ),
            header=("Tasks with 3D annotation",),
            row_header="Method",
            fps=True,
            layout="main",
            reference="uad",
        ),
        Table(
            "losses",
            "Ablation on the loss functions (Tab. 3)",
            "tab:ablate-loss",
            rows.losses(),
            header=("L_spat", "L_drm", "L_dir", "L_cons", "L_imi"),
            reference="all",
            claims=CLAIMS["losses"],
        ),
        Table(
            "dreaming",
            "Ablation on the dreaming decoder (Tab. 4)",
            "tab:ablate-decoder",
            rows.dreaming(),
            header=("Circular Update", "Dreaming Loss"),
            reference="both",
            claims=CLAIMS["dreaming"],
            train_terms=("drm",),
        ),
        Table(
            "direction",
            "Ablation on direction-aware learning (Tab. 5)",
            "tab:ablate-dap",
            rows.direction(),
            header=("Directional Augment", "Directional Consistency"),
            reference="augment_consistency",
            claims=CLAIMS["direction"],
        ),
        Table(
            "angular",
            "Ablation on the angular design (Tab. 6)",
            "tab:ablate-angular",
            (
                Row("none", "1", (NO,), {"model.angular": False}),
                Row("angular", "2", (YES,), {"model.angular": True}),
            ),
            header=("Angular Design",),
            reference="angular",
            claims=CLAIMS["angular"],
        ),
        Table(
            "scenes",
            "Performance per driving command (Tab. 7); * = without direction-aware learning",
            "tab:ablate-dirsample",
            (
                Row("uad_star", "UAD* (Ours)", (), {"model.augment.rotations": [], "model.loss.cons": 0.0}),
                Row("uad", "UAD (Ours)", (), {"model.augment.rotations": ROTATIONS, "model.loss.cons": 1.0}),
            ),
            row_header="Method",
            layout="command",
            reference="uad",
            claims=CLAIMS["scenes"],
        ),
        Table(
            "detection_head",
            "Ablation on the 3D detection head (Tab. 8); row 2 trains with GT 3D boxes",
            "tab:ablate-3dhead",
            rows.detection_head(),
            header=("Detection Head",),
            reference="none",
            claims=CLAIMS["detection_head"],
        ),
        Table(
            "partition_angle",
            "Ablation on the partition angle",
            "tab:ablate-partition",
            rows.partition_angle(),
            header=("Partition Angle",),
            fps=True,
            reference="theta_4",
            claims=CLAIMS["partition_angle"],
        ),
        Table(
            "delta",
            "Ablation on the direction threshold",
            "tab:ablate-direction",
            rows.delta(),
            header=("Threshold (m)",),
            reference="delta_1_2",
            claims=CLAIMS["delta"],
        ),
        Table(
            "backbone",
            "Ablation on backbones and pre-trained weights",
            "tab:ablate-backbone",
            rows.backbone(),
            header=("Backbone", "Pretrained Weight"),
            fps=True,
            reference="r101_nuimages",
        ),
        Table(
            "gt_boxes",
            "Ablation on 2D object boxes in pretext label generation",
            "tab:ablate-backbone-pseudo",
            rows.gt_boxes(),
            header=("Backbone", "2D Object Box"),
            fps=True,
            reference="r101_pseudo",
            claims=CLAIMS["gt_boxes"],
        ),
        Table(
            "roi",
            "Ablation on the settings of ROI generation",
            "tab:ablate-pseudo",
            rows.roi(),
            header=("Conf. Thresh", "Prompt Words", "Rule Filter"),
            reference="rule_filter",
            claims=CLAIMS["roi"],
        ),
        Table(
            "resolution",
            "Backbones, image sizes and BEV resolutions",
            "tab:ablate-bev",
            (
                Row(
                    "r50_640x360",
                    "4",
                    ("R50", "640×360", "100×100"),
                    {**rows.TINY, "model.encoder.layers": 3},
                    {"model": "uad_tiny"},
                ),
                Row(
                    "r50_1600x900",
                    "5",
                    ("R50", "1600×900", "200×200"),
                    {**rows.BASE, "model.backbone.name": "resnet50"},
                    {"model": "uad_base"},
                ),
                Row(
                    "r101_1600x900",
                    "6",
                    ("R101", "1600×900", "200×200"),
                    {**rows.BASE, "model.backbone.name": "resnet101"},
                    {"model": "uad_base"},
                ),
            ),
            header=("Backbone", "Image Size", "BEV Resolution"),
            fps=True,
            reference="r101_1600x900",
        ),
    )
}


def table_of(name: str) -> Table:
    if name not in TABLES:
        raise KeyError(f"unknown ablation table {name!r} (known: {sorted(TABLES)})")
    return TABLES[name]
