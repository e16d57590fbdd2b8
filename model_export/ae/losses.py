"""The auto-encoder's losses, as in the paper: lambda_1 L_rec + lambda_2 L_panel + lambda_3 L_stitch + lambda_4 L_BCE,
an optional lambda_5 L_vertex (ours, session 11): the vertex error that Panel L2 measures, and an optional
lambda_6 L_placement (ours, session 13): each panel's translation, which the vertex term alone let drift.

All on standardized features (B, R, 29), R = 39 * 37 edge rows; `real` marks the ground truth's edges.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F

from service.pattern import representation as rep

CONTINUOUS = torch.as_tensor(rep.CONTINUOUS_COLUMNS)
BINARY = torch.as_tensor(rep.BINARY_COLUMNS)
LOOP_SCALE_CM = 10.0  # a loop left open by this much costs 1
VERTEX_SCALE_CM = 10.0  # a vertex this far from the truth's costs 1
PLACEMENT_SCALE_CM = 10.0  # a panel placed this far from the truth's place costs 1


def closed_loop_vertex_errors(edge_errors: torch.Tensor, edge_lengths: torch.Tensor, real: torch.Tensor) -> torch.Tensor:
    """Where a panel's vertices land against the truth's, (B, S, E, 2) cm, from its edges' vector errors (B, S, E, 2)
    cm, after the decoder's loop repair: edges laid end to end from the first vertex, the gap left at the end spread
    over the edges in proportion to their length (`postprocess`, lengths (B, S, E) cm). Entry k is the end of edge k;
    the last real edge ends on the first vertex again (error 0). `real` (B, S, E) masks the panel's edges."""
    edge_errors = edge_errors * real[..., None]
    walked = edge_errors.cumsum(dim=2)  # (B, S, E, 2): vertex errors of the open walk
    gap = walked[:, :, -1:, :]  # (B, S, 1, 2): the loop's gap (padding adds 0)
    lengths = edge_lengths * real
    share = lengths.cumsum(dim=2) / lengths.sum(dim=2, keepdim=True).clamp(min=1e-6)  # (B, S, E)
    return (walked - share[..., None] * gap) * real[..., None]


def autoencoder_losses(pred, target, stitch_pairs, vector_std, weights=(5.0, 1.0, 1.0, 1.0), vector_mean=None,
                       translation_std=None) -> dict[str, torch.Tensor]:
    """pred, target (B, R, 29); stitch_pairs (B, P, 2) row indices, -1 padded; vector_std, vector_mean (2,) cm of the
    edge vector columns (the mean only for L_vertex); translation_std (3,) cm of the translation columns (only for
    L_placement). `weights`: lambda_1..4, then lambda_5 of L_vertex and lambda_6 of L_placement (0 if absent)."""
    real = target[..., rep.EDGE_MASK] > 0  # (B, R)
    real_f = real.float()
    n_real = real_f.sum().clamp(min=1.0)

    # L_rec: MSE of the continuous values on real edges.
    err = (pred[..., CONTINUOUS] - target[..., CONTINUOUS]) ** 2  # (B, R, 19)
    rec = (err.mean(dim=-1) * real_f).sum() / n_real

    # L_panel: each panel's edge vectors (cm) must add up to zero, a closed loop.
    # The ground truth's loop is closed, so the predicted loop's gap is the sum of the per-edge errors (cm).
    b = pred.shape[0]
    panel_sum = ((pred[..., 0:2] - target[..., 0:2]) * vector_std * real_f[..., None]).reshape(b, rep.NUM_SLOTS, -1, 2).sum(2)  # (B, 39, 2)
    real_panels = real.reshape(b, rep.NUM_SLOTS, -1).any(-1).float()  # (B, 39)
    panel = ((panel_sum / LOOP_SCALE_CM) ** 2).sum(-1).mul(real_panels).sum() / real_panels.sum().clamp(min=1.0)

    # L_stitch: both sides of a ground-truth stitch get the same tag.
    valid = stitch_pairs[..., 0] >= 0  # (B, P)
    safe = stitch_pairs.clamp(min=0)
    tags = pred[..., 11:14]  # (B, R, 3)
    tag_a = torch.gather(tags, 1, safe[..., 0:1].expand(-1, -1, 3))  # (B, P, 3)
    tag_b = torch.gather(tags, 1, safe[..., 1:2].expand(-1, -1, 3))
    stitch = (((tag_a - tag_b) ** 2).sum(-1) * valid.float()).sum() / valid.float().sum().clamp(min=1.0)

    # L_BCE: the binary flags of real edges, and the edge mask everywhere (padding included).
    flags = (target[..., BINARY] > 0).float()  # (B, R, 10)
    bce_all = F.binary_cross_entropy_with_logits(pred[..., BINARY], flags, reduction="none")  # (B, R, 10)
    bce = (bce_all.mean(-1) * real_f).sum() / n_real + bce_all[..., 4].mean()  # column 4 of BINARY is the edge mask

    total = weights[0] * rec + weights[1] * panel + weights[2] * stitch + weights[3] * bce
    losses = {"loss": total, "rec": rec, "panel": panel, "stitch": stitch, "bce": bce}
    if len(weights) > 4 and weights[4]:
        # L_vertex: each panel's vertices, re-based at its first vertex and its loop closed as the repair closes it,
        # against the truth's: the error Panel L2 measures, where L_rec weighs every edge's vector error alone and
        # L_panel only their sum. Errors that drift one way along a long outline (a skirt's hem) add up here.
        shape = (b, rep.NUM_SLOTS, -1, 2)
        errors = ((pred[..., 0:2] - target[..., 0:2]) * vector_std).reshape(shape)  # (B, 39, E, 2) cm
        lengths = (target[..., 0:2] * vector_std + vector_mean).reshape(shape).norm(dim=-1)  # (B, 39, E) cm
        vertex_err = closed_loop_vertex_errors(errors, lengths, real_f.reshape(b, rep.NUM_SLOTS, -1))
        losses["vertex"] = ((vertex_err / VERTEX_SCALE_CM) ** 2).sum(-1).sum() / n_real
        losses["loss"] = losses["loss"] + weights[4] * losses["vertex"]
    if len(weights) > 5 and weights[5]:
        # L_placement: each panel's translation as the decoder's repair reads it (the mean over the panel's edge
        # rows), against the truth's, in cm. The panel's 3D place decides which edges a stitch can pair, so a
        # decoder that trades placement for outline precision loses stitches (session 11's vertex fine-tune).
        shape = (b, rep.NUM_SLOTS, -1, 3)
        real_rows = real_f.reshape(b, rep.NUM_SLOTS, -1, 1)  # (B, 39, E, 1)
        offsets = ((pred[..., rep.TRANSLATION] - target[..., rep.TRANSLATION]) * translation_std).reshape(shape)  # (B, 39, E, 3) cm
        panel_offset = (offsets * real_rows).sum(2) / real_rows.sum(2).clamp(min=1.0)  # (B, 39, 3) cm
        placement = ((panel_offset / PLACEMENT_SCALE_CM) ** 2).sum(-1)  # (B, 39)
        losses["placement"] = placement.mul(real_panels).sum() / real_panels.sum().clamp(min=1.0)
        losses["loss"] = losses["loss"] + weights[5] * losses["placement"]
    return losses
