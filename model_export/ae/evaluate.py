"""Evaluation of the shipped auto-encoder through onnxruntime, on decoded JSON (the paper's Table 2)."""

from __future__ import annotations

import sys

import numpy as np
from tqdm import tqdm

from model_export.data import Sample
from service.inference.autoencoder import PatternAutoEncoderRuntime
from service.pattern.metrics import ReconstructionScores, codebook_usage
from service.pattern.postprocess import decode_and_validate
from service.pattern.representation import RepresentationError, encode_pattern
from service.pattern.spec import SpecificationError


def evaluate_autoencoder(runtime: PatternAutoEncoderRuntime, samples: list[Sample], batch_size: int = 32,
                         search_steps: int = 0) -> dict:
    """Reconstruct every sample and score it; returns the metrics, codebook usage and failures. `search_steps` > 0:
    each pattern encoded alone and its codes searched (`encode_latent`), as /encode and `sewingldm reconstruct` do;
    0: the encoder run on batches of `batch_size` (its int8 activations are quantized per batch, so a few codes differ from
    a pattern's encoded alone: Panel L2 1.432 cm against 1.423 on the validation split)."""
    scores = ReconstructionScores()
    codes_all, skipped = [], []
    for start in tqdm(range(0, len(samples), batch_size), desc="evaluate ae", unit="batch", disable=not sys.stderr.isatty()):
        batch, specs, features = samples[start : start + batch_size], [], []
        for sample in batch:
            try:
                spec = sample.load_pattern()
                features.append(encode_pattern(spec, max_edges=runtime.max_edges).edge_features)
                specs.append((sample.sample_id, spec))
            except (SpecificationError, RepresentationError):
                skipped.append(sample.sample_id)
        if not specs:
            continue
        if search_steps:
            codes = np.stack([runtime.encode_latent(spec, search_steps) for _, spec in specs])  # (B, T, d)
        else:
            codes = runtime.quantize(runtime.encode_features(np.stack(features)))
        codes_all.append(codes)
        outputs = runtime.decode_outputs(codes)
        for (sample_id, spec), output in zip(specs, outputs):
            decoded = decode_and_validate(output)
            scores.add(spec, decoded.specification, decoded.valid, sample_id)
    summary = scores.summary()
    if codes_all:
        used, usage = codebook_usage(np.concatenate(codes_all), runtime.levels)
        summary.update(codebook_used=float(used), codebook_usage=usage)
    summary["skipped"] = float(len(skipped))
    return {"metrics": summary, "failures": scores.failure_ids, "skipped": skipped}


def format_metrics(metrics: dict) -> str:
    m = metrics
    return (
        f"patterns {int(m['patterns'])}: Panel Acc {100 * m['panel_acc']:.2f}%, Edge Acc {100 * m['edge_acc']:.2f}%, "
        f"Panel L2 {m['panel_l2_cm']:.3f} cm, Rot L2 {m['rotation_l2']:.4f}, Transl L2 {m['translation_l2_cm']:.3f} cm, "
        f"Stitch Acc {100 * m['stitch_acc']:.2f}%, Failure rate {100 * m['failure_rate']:.2f}%, "
        f"codebook usage {m.get('codebook_usage', 0.0) * 100:.2f}% ({int(m.get('codebook_used', 0))} codes)"
    )
