"""Training arrays of the diffusion model, from a built dataset and the committed ONNX models.

    latents (N, 39, S) float32    the auto-encoder's codes of each pattern, slot tokens (39 G x d -> 39 x G d;
                                  1.x: 312 x 6 -> 39 x 48)
    text (N, K, L, 384) float16   the text encoder's token features of K captions each; text_mask (N, K, L)
    null_text (L, 384), null_mask (L,)   the features of the empty prompt: the unconditional input of guidance
    sketches (N, 2, V, 128, 128) uint8, body (N, 26) float32, validation (N,) bool

Latents and text features are cached beside the dataset under names that carry the models' sha256, so a new
auto-encoder or text encoder never reuses stale features. A new text cache takes the features of the captions that
a set beside it already has in a cache of the same text encoder (generator 2's step-2 set holds its step-1 set's
samples and so their captions) and encodes only the rest.
"""

from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from tqdm import tqdm

from model_export.dataset import load_dataset
from service.inference.autoencoder import PatternAutoEncoderRuntime, latent_space_of, reference_file
from service.inference.models import MODEL_DIR
from service.inference.text_encoder import TextEncoderRuntime
from service.pattern.representation import NUM_SLOTS


def slot_tokens(latent: np.ndarray) -> np.ndarray:
    """(..., 39 G, d) auto-encoder latent -> (..., 39, G d) slot tokens (slot-major, as the AE lays them out)."""
    return latent.reshape(*latent.shape[:-2], NUM_SLOTS, -1)


@dataclass
class DiffusionData:
    ids: list[str]
    latents: np.ndarray
    text: np.ndarray
    text_mask: np.ndarray
    null_text: np.ndarray
    null_mask: np.ndarray
    sketches: np.ndarray
    body: np.ndarray
    validation: np.ndarray
    captions: list[list[str]]
    attributes: list[dict]
    latent_space: dict  # the auto-encoder whose codes these latents are (`latent_space_of`)


@dataclass
class EncodedPrompts:
    """Prompts already encoded by one text encoder: prompt -> row of `features` (R, L, 384) and `mask` (R, L)."""

    row_of: dict[str, int]
    features: np.ndarray
    mask: np.ndarray


def encode_texts(encoder: TextEncoderRuntime, prompts: list[str], batch: int = 64,
                 known: EncodedPrompts | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Token features (n, L, 384) float16 padded to the longest prompt, mask (n, L) bool. Each distinct prompt is
    encoded once: captions repeat across samples (a design's body-varied re-makes share its captions); a prompt in
    `known` (the same encoder's features) is copied, not encoded. Positions past a prompt's mask hold no meaning."""
    distinct = list(dict.fromkeys(prompts))
    reused = [p for p in distinct if known is not None and p in known.row_of]
    new = [p for p in distinct if known is None or p not in known.row_of]
    chunks = []
    for start in tqdm(range(0, len(new), batch), desc="text features", unit="batch"):
        chunks.append(encoder.encode(new[start : start + batch]))
    reused_rows = np.array([known.row_of[p] for p in reused], dtype=np.int64) if reused else np.zeros(0, dtype=np.int64)
    reused_lengths = known.mask[reused_rows].sum(axis=1) if reused else np.zeros(0, dtype=np.int64)  # masks are prefixes
    length = max([f.shape[1] for f, _ in chunks] + [int(reused_lengths.max()) if reused else 1])
    features = np.zeros((len(distinct), length, 384), dtype=np.float16)
    mask = np.zeros((len(distinct), length), dtype=bool)
    row = 0
    for f, m in chunks:
        features[row : row + len(f), : f.shape[1]] = f
        mask[row : row + len(f), : f.shape[1]] = m
        row += len(f)
    for source, used in zip(reused_rows, reused_lengths):
        features[row, :used] = known.features[source, :used]
        mask[row, :used] = True
        row += 1
    del known  # the caller passes it for this call only: its arrays (GBs) are freed before the gather below
    row_of = {prompt: i for i, prompt in enumerate(new + reused)}
    rows = np.fromiter((row_of[p] for p in prompts), dtype=np.int64, count=len(prompts))
    if reused:
        print(f"text features: {len(reused)} of {len(distinct)} distinct captions reused, {len(new)} encoded")
    return features[rows], mask[rows]  # (n, L, 384), (n, L)


def encoded_prompts_beside(dataset_dir: Path, text_tag: str) -> EncodedPrompts | None:
    """The captions, with their features, of the largest text cache of the same encoder (`text_tag`) in another
    built set beside `dataset_dir`, or None."""
    name = re.compile(rf"text_{re.escape(text_tag)}_(\d+)\.npz")  # text_<tag>_<n samples>.npz
    caches = {c: int(m.group(1)) for c in dataset_dir.parent.glob(f"*/text_{text_tag}_*.npz") if (m := name.fullmatch(c.name))
              and c.parent.resolve() != dataset_dir.resolve() and (c.parent / "captions.jsonl").exists()}
    if not caches:
        return None
    cache, n = max(caches.items(), key=lambda item: item[1])
    lines = (cache.parent / "captions.jsonl").read_text(encoding="utf-8").splitlines()
    flat = [c for line in lines[:n] if line for c in json.loads(line)["captions"]]
    with np.load(cache) as cached:
        features, mask = cached["text"], cached["text_mask"]  # (n, K, L, 384), (n, K, L)
    features, mask = features.reshape(-1, *features.shape[2:]), mask.reshape(-1, mask.shape[-1])
    if len(flat) != len(features):
        return None  # not the captions this cache was made from
    return EncodedPrompts({p: i for i, p in enumerate(flat)}, features, mask)


def prepare_diffusion_data(dataset_dir: str | Path, model_dir: str | Path = MODEL_DIR, limit: int = 0,
                           with_text: bool = True) -> DiffusionData:
    """The training arrays of `dataset_dir`'s first `limit` samples (0: all). with_text=False leaves the text
    features out (empty arrays of L = 0 tokens): the fusion's pretraining reads sketches, bodies and latents only, and
    the text cache of a large set is several GB."""
    dataset_dir = Path(dataset_dir)
    built = load_dataset(dataset_dir)
    n = len(built["index"]["ids"]) if not limit else min(limit, len(built["index"]["ids"]))
    autoencoder = PatternAutoEncoderRuntime(model_dir, reference=True)  # the float encoder: torch's codes
    text_encoder = TextEncoderRuntime(model_dir)
    latent_space = latent_space_of(autoencoder)
    # The cache is named by the encoder file that writes the codes, not by the space: an encoder refit on the same
    # frozen decoder shares the space but writes other codes.
    ae_tag = reference_file(autoencoder.entry["files"], "encoder")["sha256"][:12]
    te_tag = text_encoder.entry["files"]["model"]["sha256"][:12]

    latent_cache = dataset_dir / f"latents_{ae_tag}_{n}.npy"
    if latent_cache.exists():
        latents = np.load(latent_cache)
    else:
        rows = []
        features = built["edge_features"][:n]
        for start in tqdm(range(0, n, 32), desc="latents", unit="batch"):
            rows.append(autoencoder.quantize(autoencoder.encode_features(features[start : start + 32])))
        latents = slot_tokens(np.concatenate(rows).astype(np.float32))  # (N, 39, S)
        np.save(latent_cache, latents)

    captions = built["captions"][:n]
    k = len(captions[0])
    text_cache = dataset_dir / f"text_{te_tag}_{n}.npz"
    if not with_text:
        text, text_mask = np.zeros((n, k, 0, 384), dtype=np.float16), np.zeros((n, k, 0), dtype=bool)
        null_text, null_mask = np.zeros((0, 384), dtype=np.float16), np.zeros(0, dtype=bool)
    elif text_cache.exists():
        with np.load(text_cache) as cached:
            text, text_mask, null_text, null_mask = cached["text"], cached["text_mask"], cached["null_text"], cached["null_mask"]
    else:
        flat = [c for sample in captions for c in sample]
        features, mask = encode_texts(text_encoder, flat, known=encoded_prompts_beside(dataset_dir, te_tag))
        text = features.reshape(n, k, *features.shape[1:])
        text_mask = mask.reshape(n, k, -1)
        null_features, null_m = text_encoder.encode([""])
        null_text = np.zeros(text.shape[2:], dtype=np.float16)
        null_mask = np.zeros(text.shape[2], dtype=bool)
        null_text[: null_features.shape[1]] = null_features[0]
        null_mask[: null_features.shape[1]] = null_m[0]
        partial = text_cache.with_name(text_cache.stem + ".partial.npz")  # renamed when whole: never read half-written
        np.savez(partial, text=text, text_mask=text_mask, null_text=null_text, null_mask=null_mask)
        os.replace(partial, text_cache)
    return DiffusionData(
        ids=built["index"]["ids"][:n],
        latents=latents,
        text=text,
        text_mask=text_mask,
        null_text=null_text,
        null_mask=null_mask,
        sketches=built["sketches"][:n],
        body=built["body"][:n],
        validation=np.array(built["index"]["validation"][:n], dtype=bool),
        captions=captions,
        attributes=built["attributes"][:n],
        latent_space=latent_space,
    )
