"""The codes the installed generator draws for training samples, beside each sample's own pattern: pairs that teach a
decoder what a drawn code most likely meant (`TrainConfig.drawn_codes` of the auto-encoder's training).

The generator's first draw of a sample (`PatternGenerator.sample_latents` on the request the evaluation makes of it,
attempt 0, the slots its prompt and sketch fix held) misses the encoder's codes of the same pattern: on 60 training
patterns with a prompt, a sketch and the body, 75% of the values of the slots filled in both are right, 15% one level
off and 10% two or more (docs/results.md, session 33). It fits training patterns no better than validation ones, so
pairs drawn for training samples show the misses it makes on patterns it never saw.

Only samples of the training split are drawn (`split_samples`, the split the generator's evaluation holds out), and
only draws whose panel set is the sample's: the pairs teach geometry, not which panels a garment has. The file is
written every `SAVE_EVERY` samples and a rerun continues where it stopped; a file holds one set of conditions and one
seed (a rerun with others would skip the samples already visited), so each gets its own.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from model_export.data import find_samples, split_samples
from model_export.diffusion.evaluate import sample_request
from service.inference.pipeline import DEFAULT_GUIDANCE, DEFAULT_STEPS, PatternGenerator, attempt_guidance
from service.pattern import representation as rep
from service.pattern.panel_slots import occupied_slots

SAVE_EVERY = 200


def _save(path: Path, rows: dict[str, list]) -> None:
    np.savez(path, codes=np.stack(rows["codes"]).astype(np.int8), features=np.stack(rows["features"]).astype(np.float32),
             ids=np.array(rows["ids"]), seeds=np.array(rows["seeds"], dtype=np.int64), conditions=np.array(rows["conditions"]),
             visited=np.array(rows["visited"]))


def build_drawn_codes(src: str, out: str, conditions: tuple[str, ...], seed: int = 0, limit: int = 0,
                      model_dir=None, threads: int | None = None) -> dict:
    """Draw each training sample of `src` once (noise seed `seed`, `conditions`) and keep the draws whose panel set is
    the sample's: `codes` (N, T, d) int8 levels, `features` (N, R, 29) the sample's raw edge features, `ids`. Returns
    the counts."""
    path = Path(out)
    train, _ = split_samples(find_samples(src))
    samples = train[:limit] if limit else train
    generator = PatternGenerator(model_dir, threads)
    autoencoder = generator.autoencoder
    rows: dict[str, list] = {"codes": [], "features": [], "ids": [], "seeds": [], "conditions": [], "visited": []}
    if path.exists():  # a rerun continues
        done = np.load(path)
        rows = {key: list(done[key]) for key in rows}
    visited = set(rows["visited"])
    started, other_set, skipped = time.time(), 0, 0
    todo = [s for s in samples if s.sample_id not in visited]
    for k, sample in enumerate(tqdm(todo, desc="drawn codes", unit="sample", disable=not sys.stderr.isatty())):
        if k and k % SAVE_EVERY == 0 and rows["codes"]:
            _save(path, rows)
        rows["visited"].append(sample.sample_id)
        try:
            request, _ = sample_request(sample, conditions, seed, DEFAULT_STEPS, DEFAULT_GUIDANCE)
            spec = sample.load_pattern()
            features = rep.encode_pattern(spec, max_edges=autoencoder.max_edges).edge_features  # (R, 29)
        except (ValueError, rep.RepresentationError):
            skipped += 1
            continue
        latent = generator.sample_latents(generator.condition_feeds(request), request, [0], [0],
                                          attempt_guidance(request.guidance, 0), generator.empty_slots(request))[0]
        drawn = autoencoder.decode_latent(latent).specification  # None where nothing could be decoded
        if drawn is None or not np.array_equal(occupied_slots(drawn.pattern.panels), occupied_slots(spec.pattern.panels)):
            other_set += 1
            continue
        rows["codes"].append(np.round(latent * autoencoder.levels).astype(np.int8))
        rows["features"].append(features.astype(np.float32))
        rows["ids"].append(sample.sample_id)
        rows["seeds"].append(seed)
        rows["conditions"].append(",".join(conditions))
    if rows["codes"]:
        _save(path, rows)
    summary = {"pairs": len(rows["codes"]), "drawn": len(todo), "other_panel_set": other_set, "skipped": skipped,
               "seconds": time.time() - started}
    print("summary: " + ", ".join(f"{k} {v:.1f}" if isinstance(v, float) else f"{k} {v}" for k, v in summary.items()))
    return summary
