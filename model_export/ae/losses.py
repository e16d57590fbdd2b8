"""The auto-encoder's losses, as in the paper: lambda_1 L_rec + lambda_2 L_panel + lambda_3 L_stitch + lambda_4 L_BCE.

All on standardized features (B, R, 29), R = 39 * 37 edge rows; `real` marks the ground truth's edges.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F

from service.pattern import representation as rep

CONTINUOUS = torch.as_tensor(rep.CONTINUOUS_COLUMNS)
BINARY = torch.as_tensor(rep.BINARY_COLUMNS)
LOOP_SCALE_CM = 10.0  # a loop left open by this much costs 1


def autoencoder_losses(pred, target, stitch_pairs, vector_std, weights=(5.0, 1.0, 1.0, 1.0)) -> dict[str, torch.Tensor]:
    """pred, target (B, R, 29); stitch_pairs (B, P, 2) row indices, -1 padded; vector_std (2,) cm of the edge vector columns."""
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
    return {"loss": total, "rec": rec, "panel": panel, "stitch": stitch, "bce": bce}
