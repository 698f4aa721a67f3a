"""Component behaviour: partition, masking, empty sectors, rotations, circular update, alignment."""

import math

import torch

from uad.geometry import BevGrid, angular_labels, rotate_bev, rotate_points
from uad.model import UAD
from uad.model.angular import AngularPerception, Partition
from uad.model.attention import MaskedCrossAttention
from uad.model.config import DecoderConfig, PerceptionConfig
from uad.model.direction_aware import rotate_features
from uad.model.dreaming_decoder import DreamingDecoder, DreamingLayer
from uad.model.example_batch import toy_config
from uad.model.losses import consistency_loss
from uad.model.temporal_self_attention import align_previous_bev


def test_partition_visits_every_cell_once_and_equals_a_naive_loop():
    grid, theta = BevGrid(20, 51.2), 4.0
    part = Partition(grid, theta, angular=True, channels=8)
    assert torch.equal(
        torch.bincount(part.index[part.valid], minlength=400), torch.ones(400, dtype=torch.long)
    )
    bev = torch.randn(2, 8, 20, 20)
    feats = part(bev)  # (B, K, N, C)
    for k in range(part.num_tokens):
        naive = []
        for i, y in enumerate(grid.centers().tolist()):
            for j, x in enumerate(grid.centers().tolist()):
                if int((math.degrees(math.atan2(y, x)) % 360.0) // theta) == k:
                    naive.append((i, j))
        got = part.index[k][part.valid[k]].tolist()
        assert sorted(got) == sorted(i * 20 + j for i, j in naive)
        for n, cell in enumerate(got):
            assert torch.equal(feats[:, k, n], bev[:, :, cell // 20, cell % 20])
        assert (feats[:, k, len(got) :] == 0).all()


def test_model_partition_and_labels_share_one_index():
    model = UAD(toy_config())
    mask = (torch.rand(2, 20, 20) > 0.97).to(torch.uint8)
    y = model.sectors.labels(mask)
    feats = model.sectors(mask[:, None].float())[..., 0]  # the mask gathered like a feature map
    assert torch.equal(y, feats.amax(-1))
    assert torch.equal(y, angular_labels(mask, model.sectors.cell_token, model.sectors.num_tokens))


def test_rotated_scene_gives_rotated_labels():
    part = Partition(BevGrid(20, 51.2), 6.0, angular=True, channels=8)  # 90 degrees = 15 sectors
    mask = (torch.rand(3, 20, 20) > 0.9).to(torch.uint8)
    shift = part.num_tokens // 4
    assert torch.equal(part.labels(rotate_bev(mask, 90)), torch.roll(part.labels(mask), shift, dims=-1))


def test_padded_points_get_zero_weight_and_empty_sectors_output_zero():
    torch.manual_seed(0)
    part = Partition(BevGrid(20, 51.2), 4.0, angular=True, channels=16)
    empty = ~part.valid.any(-1)
    assert empty.any(), "a 20x20 grid with theta=4 has sectors without a cell centre"
    perception = AngularPerception(PerceptionConfig(heads=2, ffn_dim=32), 16, part.num_tokens, with_head=True)
    decoder = DreamingDecoder(DecoderConfig(heads=2), 16, steps=3, dream=True)
    feats = part(torch.randn(2, 16, 20, 20))
    noisy = torch.where(part.valid[None, :, :, None], feats, 1e4 * torch.randn_like(feats))
    q, logits = perception(feats, part.valid, part.encoding)
    q_noisy, logits_noisy = perception(noisy, part.valid, part.encoding)
    assert torch.equal(q, q_noisy) and torch.equal(logits, logits_noisy)
    nbr = part.neighbours(1)
    out, out_noisy = decoder(q, feats, part.valid, nbr), decoder(q, noisy, part.valid, nbr)
    assert torch.equal(out["queries"], out_noisy["queries"]) and torch.isfinite(out["kl"]).all()
    attn = MaskedCrossAttention(16, 2)
    s = attn(q[:, :, None], feats, part.valid[:, None, :])[:, :, 0]  # (B, K, C)
    assert torch.isfinite(s).all() and (s[:, empty] == 0).all() and (s[:, ~empty] != 0).any()


def test_bev_rotation_four_quarter_turns_is_identity_and_cons_zero_when_consistent():
    bev = torch.randn(2, 8, 20, 20)
    x = bev
    for _ in range(4):
        x = rotate_features(x, 90)
    assert torch.equal(x, bev)
    traj = torch.randn(2, 6, 2)
    consistent = {r: rotate_points(traj, math.radians(r)) for r in (90, 180, 270)}
    assert consistency_loss(consistent, traj).abs() < 1e-6
    assert consistency_loss({90: traj}, traj) > 0.1


def test_circular_update_switch():
    torch.manual_seed(0)
    part = Partition(BevGrid(20, 51.2), 12.0, angular=True, channels=16)
    feats = part(torch.randn(2, 16, 20, 20))
    q0 = torch.randn(2, part.num_tokens, 16)
    frozen = DreamingDecoder(DecoderConfig(heads=2, circular_update=False), 16, 4, dream=False)
    seen = frozen(q0, feats, part.valid, part.neighbours(1), return_features=True)["features"]
    assert all(torch.equal(f, feats) for f in seen)
    moving = DreamingDecoder(DecoderConfig(heads=2), 16, 4, dream=False)
    seen = moving(q0, feats, part.valid, part.neighbours(1), return_features=True)["features"]
    assert not torch.equal(seen[1], feats) and (seen[-1][:, ~part.valid] == 0).all()


def test_windowed_gather_matches_full_attention_when_it_covers_every_sector():
    torch.manual_seed(0)
    part = Partition(BevGrid(12, 51.2), 40.0, angular=True, channels=16)  # K = 9
    layer = DreamingLayer(DecoderConfig(heads=2), 16, dream=False)
    feats, q = part(torch.randn(1, 16, 12, 12)), torch.randn(1, 9, 16)
    everything = (torch.arange(9).expand(9, 9), torch.ones(9, 9, dtype=torch.bool))
    _, f_gather, _ = layer(q, feats, part.valid, everything)
    _, f_full, _ = layer(q, feats, part.valid, None)
    assert torch.allclose(f_gather, f_full, atol=1e-5)
    index, valid = part.neighbours(1)
    assert index.shape == (9, 3) and index[0].tolist() == [8, 0, 1] and valid.all()


def test_cell_tokens_for_the_no_angular_ablation():
    part = Partition(BevGrid(6, 3.0), 4.0, angular=False, channels=8)
    mask = (torch.rand(2, 6, 6) > 0.5).to(torch.uint8)
    assert part.num_tokens == 36 and part.max_cells == 1
    assert torch.equal(part.labels(mask), mask.flatten(1).float())
    index, valid = part.neighbours(1)
    assert valid[0].sum() == 4 and valid[7].sum() == 9  # corner cell vs interior cell
    assert set(index[7][valid[7]].tolist()) == {0, 1, 2, 6, 7, 8, 12, 13, 14}


def test_previous_bev_alignment_follows_ego_motion():
    grid = BevGrid(8, 4.0)  # 1 m cells
    prev = torch.randn(1, 3, 8, 8)
    eye = torch.eye(4)[None]
    assert torch.allclose(align_previous_bev(prev, eye, eye, grid), prev, atol=1e-6)
    behind = eye.clone()
    behind[0, 1, 3] = -1.0  # the previous frame's origin lies 1 m behind the current one
    aligned = align_previous_bev(prev, behind, eye, grid)
    assert torch.allclose(aligned[:, :, :-1], prev[:, :, 1:], atol=1e-5)  # cell i now holds prev row i+1
    assert aligned[:, :, -1].abs().max() < 1e-6
