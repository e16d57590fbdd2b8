"""The pattern auto-encoder at run time: specification -> bounded latent codes -> specification.

    encoder: edge_features (B, R, 29) standardized -> bounded (B, T, d) = tanh(z)
    decoder: latent (B, T, d) in {-1, -1/n, ..., 1} -> edge_outputs (B, R, 29)
             (standardized continuous values; logits in the binary columns)
Quantization round(n * bounded) / n happens here, in numpy, so that codes are exact.

The service runs the int8 files (`encoder`, `decoder` in the manifest); `reference=True` loads the float
ones they were quantized from (`encoder_float`, `decoder_float`), whose codes are torch's exactly: the
generator's training latents are made with them.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..pattern import representation as rep
from ..pattern.postprocess import DecodedPattern, decode_and_validate
from ..pattern.spec import Specification
from ..pattern.standardization import FeatureStatistics, destandardize, standardize
from .models import MODEL_DIR, model_entry, session_options

AUTOENCODER = "pattern-autoencoder"


def quantize_latent(bounded: np.ndarray, levels: int) -> np.ndarray:
    """FSQ rounding of a bounded latent in [-1, 1]: round(n * bounded) / n."""
    return np.round(bounded * levels) / levels


def reference_file(files: dict, role: str) -> dict:
    """The manifest record of a network's float file ("encoder" -> `encoder_float`), where it has one."""
    return files.get(f"{role}_float", files[role])


def latent_space_of(autoencoder) -> dict:
    """What fixes an auto-encoder's latent space: the float encoder file that makes its codes (its sha256), with
    its version and latent shape. A generator records the space it learned; the service pairs it with no other."""
    return {
        "autoencoder_version": autoencoder.version,
        "encoder_sha256": reference_file(autoencoder.entry["files"], "encoder")["sha256"],
        "latent_shape": list(autoencoder.latent_shape),
    }


class LatentShapeError(ValueError):
    """A latent whose shape or values the decoder cannot take."""


class PatternAutoEncoderRuntime:
    """onnxruntime sessions of the committed auto-encoder and the statistics it was trained with."""

    def __init__(self, model_dir: str | Path = MODEL_DIR, threads: int | None = None, reference: bool = False):
        import onnxruntime as ort

        self.entry = model_entry(AUTOENCODER, model_dir)
        files = self.entry["files"]
        options = session_options(threads)
        providers = ["CPUExecutionProvider"]

        def network(role: str) -> str:
            return str(Path(model_dir) / (reference_file(files, role) if reference else files[role])["path"])

        self.encoder = ort.InferenceSession(network("encoder"), options, providers=providers)
        self.decoder = ort.InferenceSession(network("decoder"), options, providers=providers)
        self.stats = FeatureStatistics.load(Path(model_dir) / files["statistics"]["path"])
        self.latent_shape = tuple(self.entry["latent_shape"])  # (T, d)
        self.levels = int(self.entry["levels"])
        self.max_edges = int(self.entry.get("max_edges", rep.MAX_EDGES))
        # The codes of a slot no panel fills (`sewingldm export empty-slot`), what a sampler holds an empty slot at;
        # None for an entry exported without them.
        empty = self.entry.get("empty_slot_latent")
        self.empty_slot_latent = None if empty is None else np.asarray(empty["codes"], dtype=np.float32).reshape(self.latent_shape)

    @property
    def name(self) -> str:
        return AUTOENCODER

    @property
    def version(self) -> str:
        return self.entry["version"]

    def quantize(self, bounded: np.ndarray) -> np.ndarray:
        return quantize_latent(bounded, self.levels)

    def encode_features(self, edge_features: np.ndarray) -> np.ndarray:
        """Raw features (B, R, 29) -> bounded latents (B, T, d) before rounding."""
        x = standardize(np.asarray(edge_features, dtype=np.float64), self.stats).astype(np.float32)
        return self.encoder.run(None, {"edge_features": x})[0]

    def encode_latent(self, spec: Specification) -> np.ndarray:
        """A specification -> its latent codes (T, d), each value in {-1, ..., 1} in steps of 1/n."""
        features = rep.encode_pattern(spec, max_edges=self.max_edges).edge_features
        return self.quantize(self.encode_features(features[None]))[0]

    def check_latent(self, latent) -> np.ndarray:
        array = np.asarray(latent, dtype=np.float64)
        if array.shape != self.latent_shape:
            raise LatentShapeError(f"latent must have shape {list(self.latent_shape)}, not {list(array.shape)}")
        if not np.isfinite(array).all():
            raise LatentShapeError("latent values must be finite numbers")
        return array

    def decode_outputs(self, latents: np.ndarray) -> np.ndarray:
        """Latents (B, T, d), rounded to the code grid and clipped to [-1, 1] -> raw features (B, R, 29), flags as logits."""
        codes = np.clip(self.quantize(np.asarray(latents, dtype=np.float64)), -1.0, 1.0).astype(np.float32)
        out = self.decoder.run(None, {"latent": codes})[0]  # (B, R, 29) float32
        return destandardize(out, self.stats)  # float64: the products with the statistics promote it

    def decode_latent(self, latent) -> DecodedPattern:
        """Latent (T, d) -> a repaired, validated pattern (or the problems that remain)."""
        return decode_and_validate(self.decode_outputs(self.check_latent(latent)[None])[0])

    def reconstruct(self, spec: Specification) -> DecodedPattern:
        return self.decode_latent(self.encode_latent(spec))
