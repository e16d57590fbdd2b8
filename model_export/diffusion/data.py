"""Training arrays of the diffusion model, from a built dataset and the committed ONNX models.

    latents (N, 39, S) float32    the auto-encoder's codes of each pattern, slot tokens (39 G x d -> 39 x G d;
                                  1.x: 312 x 6 -> 39 x 48)
    text (N, K, L, 384) float16   the text encoder's token features of K captions each; text_mask (N, K, L)
    null_text (L, 384), null_mask (L,)   the features of the empty prompt: the unconditional input of guidance
    sketches (N, 2, V, 128, 128) uint8, body (N, 26) float32, validation (N,) bool

Latents and text features are cached beside the dataset under names that carry the models' sha256, so a new
auto-encoder or text encoder never reuses stale features.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from tqdm import tqdm

from model_export.dataset import load_dataset
from service.inference.autoencoder import PatternAutoEncoderRuntime, latent_space_of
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


def encode_texts(encoder: TextEncoderRuntime, prompts: list[str], batch: int = 64) -> tuple[np.ndarray, np.ndarray]:
    """Token features (n, L, 384) float16 padded to the longest prompt, mask (n, L) bool. Each distinct prompt is
    encoded once: captions repeat across samples (a design's body-varied re-makes share its captions)."""
    distinct = list(dict.fromkeys(prompts))
    chunks = []
    for start in tqdm(range(0, len(distinct), batch), desc="text features", unit="batch"):
        chunks.append(encoder.encode(distinct[start : start + batch]))
    length = max(f.shape[1] for f, _ in chunks)
    features = np.zeros((len(distinct), length, 384), dtype=np.float16)
    mask = np.zeros((len(distinct), length), dtype=bool)
    row = 0
    for f, m in chunks:
        features[row : row + len(f), : f.shape[1]] = f
        mask[row : row + len(f), : f.shape[1]] = m
        row += len(f)
    row_of = {prompt: i for i, prompt in enumerate(distinct)}
    rows = np.fromiter((row_of[p] for p in prompts), dtype=np.int64, count=len(prompts))
    return features[rows], mask[rows]  # (n, L, 384), (n, L)


def prepare_diffusion_data(dataset_dir: str | Path, model_dir: str | Path = MODEL_DIR, limit: int = 0) -> DiffusionData:
    dataset_dir = Path(dataset_dir)
    built = load_dataset(dataset_dir)
    n = len(built["index"]["ids"]) if not limit else min(limit, len(built["index"]["ids"]))
    autoencoder = PatternAutoEncoderRuntime(model_dir, reference=True)  # the float encoder: torch's codes
    text_encoder = TextEncoderRuntime(model_dir)
    latent_space = latent_space_of(autoencoder)
    ae_tag = latent_space["encoder_sha256"][:12]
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
    if text_cache.exists():
        with np.load(text_cache) as cached:
            text, text_mask, null_text, null_mask = cached["text"], cached["text_mask"], cached["null_text"], cached["null_mask"]
    else:
        flat = [c for sample in captions for c in sample]
        features, mask = encode_texts(text_encoder, flat)
        text = features.reshape(n, k, *features.shape[1:])
        text_mask = mask.reshape(n, k, -1)
        null_features, null_m = text_encoder.encode([""])
        null_text = np.zeros(text.shape[2:], dtype=np.float16)
        null_mask = np.zeros(text.shape[2], dtype=bool)
        null_text[: null_features.shape[1]] = null_features[0]
        null_mask[: null_features.shape[1]] = null_m[0]
        np.savez(text_cache, text=text, text_mask=text_mask, null_text=null_text, null_mask=null_mask)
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
