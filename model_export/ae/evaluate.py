"""Evaluation of the shipped auto-encoder through onnxruntime, on decoded JSON (the paper's Table 2)."""

from __future__ import annotations

import sys

import numpy as np
from tqdm import tqdm

from model_export.data import Sample
from service.inference.autoencoder import PatternAutoEncoderRuntime
from service.pattern.metrics import ReconstructionScores, codebook_usage, format_table2
from service.pattern.representation import RepresentationError
from service.pattern.spec import SpecificationError


def evaluate_autoencoder(runtime: PatternAutoEncoderRuntime, samples: list[Sample], search_steps: int = 0,
                         rounding_steps: int = 0, move_steps: int = 0) -> dict:
    """Reconstruct every sample and score it; returns the metrics, codebook usage and failures. Each pattern is
    encoded (with `search_steps` of the code search, `rounding_steps` of the rounding in stages, `move_steps` moves of
    one value) and decoded alone (`encode_and_decode`), as /encode, /decode and `sewingldm
    reconstruct` run them: the int8 networks quantize their activations per call, so a batch of 32 decodes a little
    otherwise (before session 26 the figures were batched: Panel L2 1.432 cm on the validation split, 1.423 alone)."""
    scores = ReconstructionScores()
    codes_all, skipped = [], []
    for sample in tqdm(samples, desc="evaluate ae", unit="pattern", disable=not sys.stderr.isatty()):
        try:
            spec = sample.load_pattern()
            codes, decoded = runtime.encode_and_decode(spec, search_steps, rounding_steps, move_steps)  # (T, d), its decoding
        except (SpecificationError, RepresentationError):
            skipped.append(sample.sample_id)
            continue
        codes_all.append(codes)
        scores.add(spec, decoded.specification, decoded.valid, sample.sample_id)
    summary = scores.summary()
    if codes_all:
        used, usage = codebook_usage(np.stack(codes_all), runtime.levels)
        summary.update(codebook_used=float(used), codebook_usage=usage)
    summary["skipped"] = float(len(skipped))
    return {"metrics": summary, "failures": scores.failure_ids, "skipped": skipped}


def format_metrics(metrics: dict) -> str:
    m = metrics
    return (
        format_table2(m) + ", "
        f"codebook usage {m.get('codebook_usage', 0.0) * 100:.2f}% ({int(m.get('codebook_used', 0))} codes)"
    )
