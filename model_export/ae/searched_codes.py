"""The codes that the code search finds for the auto-encoder's training patterns, beside each pattern: pairs that teach
a decoder to draw its own searched codes more precisely (`TrainConfig.drawn_codes` of the auto-encoder's training).

The installed decoder draws its training patterns to Panel L2 0.89 cm from the encoder's codes and 0.67 cm from the
codes a 50-step search finds (session 30); off the code grid it draws validation patterns to 0.35 cm (session 34). The
decoder was only ever trained on the encoder's codes. Trained on the searched codes too, one round of the alternation
an auto-decoder makes (codes fitted to the decoder, then the decoder to the codes), it can learn to draw what the
search reaches more precisely, and the search, starting from the encoder's codes as the service's does, to reach it.

The search is the service's (`code_search.search_batch`, which `code_search.search_codes` runs on a batch of one: Adam
on the pre-quantization latent, straight through the rounding, the least-loss codes kept) on the loss the service
searches with (`gradient.refinement_loss`), on a batch of patterns at once with the decoder in torch: each pattern's
loss is its own (`torch.func.vmap`), so its codes move as they would alone. One change: the codes of the slots a pattern leaves empty stay the encoder's, so the decoder is never taught
another code for an empty slot than the one the generator holds empty slots at.

The file has the layout of `sewingldm dataset drawn`'s (codes as int8 levels, raw features, ids), is written every
`SAVE_EVERY` batches and at the end, and a rerun continues where it stopped.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from model_export.ae.export import installed_autoencoder
from model_export.ae.gradient import REFINEMENT_LOSS_WEIGHTS, TAG_WEIGHT, tag_loss
from model_export.ae.losses import autoencoder_losses
from model_export.ae.model import filled_slot_tokens
from model_export.ae.train import loss_scales
from model_export.data import encode_samples, find_samples, split_samples
from service.inference import code_search
from service.pattern.standardization import standardize

CONDITIONS = "searched"  # the `conditions` column of the file: these codes were searched, not drawn
SAVE_EVERY = 8  # batches: the file is written whole (170 kB a pattern), so not after every batch


def batch_loss_gradient(decoder: torch.nn.Module, scales: dict, target: torch.Tensor):
    """Standardized targets (B, R, 29) -> gradient(codes (B, T, d)) -> (d loss_b / d codes_b (B, T, d), loss_b (B,)):
    every pattern's refinement loss on its own, as the service's gradient graph computes it for one."""
    no_pairs = torch.full((1, 1, 2), -1, dtype=torch.long)

    def one_loss(pred: torch.Tensor, truth: torch.Tensor) -> torch.Tensor:  # (R, 29), (R, 29) -> ()
        pred, truth = pred[None], truth[None]
        value = autoencoder_losses(pred, truth, no_pairs, weights=REFINEMENT_LOSS_WEIGHTS, **scales)["loss"]
        return value + TAG_WEIGHT * tag_loss(pred, truth)

    losses_of = torch.func.vmap(one_loss)

    def gradient(codes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        codes_t = torch.tensor(codes, dtype=torch.float32, requires_grad=True)
        losses = losses_of(decoder(codes_t), target)  # (B,)
        (grad,) = torch.autograd.grad(losses.sum(), codes_t)  # each loss reads only its own pattern's codes
        return grad.numpy().astype(np.float64), losses.detach().numpy().astype(np.float64)

    return gradient


def _save(path: Path, rows: dict[str, list]) -> None:
    np.savez(path, codes=np.stack(rows["codes"]).astype(np.int8), features=np.stack(rows["features"]).astype(np.float32),
             ids=np.array(rows["ids"]), seeds=np.zeros(len(rows["ids"]), dtype=np.int64),
             conditions=np.array([CONDITIONS] * len(rows["ids"])), visited=np.array(rows["visited"]),
             losses=np.stack(rows["losses"]).astype(np.float32))


def build_searched_codes(sources: list[str], out: str, steps: int = 50, limit: int = 0,
                         model_dir: str = "service/models", batch_size: int = 64, max_standardized_value: float = 16.5,
                         threads: int = 2) -> dict:
    """Search `steps` steps for the codes of each training pattern (the auto-encoder's split) of `sources` with the
    auto-encoder of `model_dir`, and write `codes` (N, T, d) int8 levels, `features` (N, R, 29) raw, `ids` and
    `losses` (N, 2): the loss of the encoder's codes and of the searched ones. Patterns with a standardized value
    beyond `max_standardized_value` are left out, as the auto-encoder's training leaves them out. Returns the counts."""
    torch.set_num_threads(threads)
    path = Path(out)
    samples = [s for src in sources for s in find_samples(src)]
    train, _ = split_samples(samples)
    samples = train[:limit] if limit else train
    model, stats = installed_autoencoder(model_dir)
    model.requires_grad_(False)
    scales = loss_scales(stats)
    groups, levels = model.cfg.groups, model.cfg.levels
    rows: dict[str, list] = {"codes": [], "features": [], "ids": [], "visited": [], "losses": []}
    if path.exists():  # a rerun continues
        done = np.load(path)
        rows = {key: list(done[key]) for key in rows}
    visited = set(rows["visited"])
    todo = [s for s in samples if s.sample_id not in visited]
    started, out_of_range, skipped = time.time(), 0, 0
    batches = range(0, len(todo), batch_size)
    for number, start in enumerate(tqdm(batches, desc="searched codes", unit="batch", disable=not sys.stderr.isatty())):
        if number and number % SAVE_EVERY == 0 and rows["codes"]:
            _save(path, rows)
        batch = todo[start:start + batch_size]
        raw, ids, skipped_ids = encode_samples(batch)  # (b, R, 29)
        skipped += len(skipped_ids)
        rows["visited"] += [s.sample_id for s in batch]
        standardized = standardize(raw.astype(np.float64), stats).astype(np.float32)  # (b, R, 29)
        keep = np.abs(standardized).max(axis=(1, 2)) <= max_standardized_value
        out_of_range += int((~keep).sum())
        if keep.any():
            raw, standardized, ids = raw[keep], standardized[keep], [i for i, k in zip(ids, keep) if k]
            target = torch.from_numpy(standardized)
            with torch.no_grad():
                bounded = torch.tanh(model.encoder(target)).numpy()  # (b, T, d)
            empty_tokens = ~filled_slot_tokens(target, groups).numpy()  # (b, 39 G)
            codes, step_losses, _ = code_search.search_batch(batch_loss_gradient(model.decoder, scales, target), bounded,
                                                             levels, steps, held=empty_tokens)
            losses = np.stack([step_losses[0], step_losses.min(axis=0)], axis=1)  # (b, 2): the encoder's, the best
            rows["codes"] += list(np.round(codes * levels).astype(np.int8))
            rows["features"] += list(raw.astype(np.float32))
            rows["ids"] += ids
            rows["losses"] += list(losses)
    if rows["codes"]:
        _save(path, rows)
    losses = np.stack(rows["losses"]) if rows["losses"] else np.zeros((0, 2))
    summary = {"pairs": len(rows["codes"]), "searched": len(todo), "out_of_range": out_of_range, "skipped": skipped,
               "encoder_loss": float(losses[:, 0].mean()) if len(losses) else 0.0,
               "searched_loss": float(losses[:, 1].mean()) if len(losses) else 0.0, "seconds": time.time() - started}
    print("summary: " + ", ".join(f"{k} {v:.3f}" if isinstance(v, float) else f"{k} {v}" for k, v in summary.items()))
    return summary
