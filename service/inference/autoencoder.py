"""The pattern auto-encoder at run time: specification -> bounded latent codes -> specification.

    encoder: edge_features (B, R, 29) standardized -> bounded (B, T, d) = tanh(z)
    decoder: latent (B, T, d) in {-1, -1/n, ..., 1} -> edge_outputs (B, R, 29)
             (standardized continuous values; logits in the binary columns)
Quantization round(n * bounded) / n happens here, in numpy, so that codes are exact.

The service runs the int8 files (`encoder`, `decoder` in the manifest); `reference=True` loads the float
ones they were quantized from (`encoder_float`, `decoder_float`), whose codes are torch's exactly: the
generator's training latents are made with them.

    decoder_gradient: (codes (1, T, d), target (1, R, 29) standardized) -> (d loss / d codes, loss (1,))
The float decoder's gradient graph (written by `sewingldm export ae`), where the entry has one: what `search_codes`
improves the encoder's codes of a given pattern with (`code_search.py`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..pattern import representation as rep
from ..pattern.metrics import ReconstructionScores
from ..pattern.postprocess import DecodedPattern, decode_and_validate
from ..pattern.spec import Specification
from ..pattern.standardization import FeatureStatistics, destandardize, standardize
from .models import MODEL_DIR, ModelUnavailable, model_entry, session_options

AUTOENCODER = "pattern-autoencoder"


def quantize_latent(bounded: np.ndarray, levels: int) -> np.ndarray:
    """FSQ rounding of a bounded latent in [-1, 1]: round(n * bounded) / n."""
    return np.round(bounded * levels) / levels


def reference_file(files: dict, role: str) -> dict:
    """The manifest record of a network's float file ("encoder" -> `encoder_float`), where it has one."""
    return files.get(f"{role}_float", files[role])


def latent_space_of(autoencoder) -> dict:
    """The latent space of an installed auto-encoder (`entry_latent_space` of its manifest entry)."""
    return entry_latent_space(autoencoder.entry)


def reads_latent_space(space: dict, entry: dict) -> bool:
    """Whether the auto-encoder of manifest entry `entry` writes and reads the codes of `space`, the latent space a
    generator records (`entry_latent_space`): the same encoder file founded both."""
    return space["encoder_sha256"] == entry_latent_space(entry)["encoder_sha256"]


def entry_latent_space(entry: dict) -> dict:
    """What fixes an auto-encoder's latent space: the float encoder file that first made its codes (its sha256),
    with that auto-encoder's version and latent shape. A generator records the space it learned; the service pairs
    it with no other. An auto-encoder fine-tuned on one frozen half of another (a decoder that learned to read the
    same codes, an encoder that learned to write codes the same decoder reads better) records its parent's space in
    its entry; one trained from scratch founds its own."""
    if "latent_space" in entry:
        return dict(entry["latent_space"])
    return {
        "autoencoder_version": entry["version"],
        "encoder_sha256": reference_file(entry["files"], "encoder")["sha256"],
        "latent_shape": list(entry["latent_shape"]),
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
        # The float decoder's gradient graph, which the code search steps with; None for an entry exported without it.
        self.gradient = (ort.InferenceSession(network("decoder_gradient"), options, providers=providers)
                         if "decoder_gradient" in files else None)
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

    def encode_latent(self, spec: Specification, search_steps: int = 0, move_steps: int = 0) -> np.ndarray:
        """A specification -> its latent codes (T, d), each value in {-1, ..., 1} in steps of 1/n: the encoder's,
        or with `search_steps` or `move_steps` > 0 the codes a search and moves from them find where they decode
        closer to `spec` (`encode_and_decode`)."""
        if search_steps or move_steps:
            return self.encode_and_decode(spec, search_steps, move_steps=move_steps)[0]
        features = rep.encode_pattern(spec, max_edges=self.max_edges).edge_features
        return self.quantize(self.encode_features(features[None]))[0]

    def encode_and_decode(self, spec: Specification, search_steps: int = 0, rounding_steps: int = 0,
                          move_steps: int = 0) -> tuple[np.ndarray, DecodedPattern]:
        """A specification -> its codes (T, d) and their repaired, validated decoding. With `search_steps` > 0 the
        codes are, of the encoder's, the search's best after every `code_search.KEEP_EVERY` of its steps (after half
        of them, for a search of fewer than twice as many) and its best after all, those that decode closest to
        `spec` (`closest_codes`). On the validation split, 50 steps: Panel L2 0.907 cm with the three, 0.927 with the
        encoder's and the search's last best alone (docs/results.md); 200 steps, 0.669 cm keeping three and 0.653
        keeping nine (session 36). With `rounding_steps` > 0 the codes that `code_search.round_in_stages` finds in
        that many steps are a candidate too (`round_codes`), and with `move_steps` > 0 those that
        `code_search.descend_by_moves` reaches from the search's best codes (or the encoder's) in that many scored
        moves (`move_codes`)."""
        features = rep.encode_pattern(spec, max_edges=self.max_edges).edge_features
        bounded = self.encode_features(features[None])[0]
        encoded = self.quantize(bounded)
        if not search_steps and not rounding_steps and not move_steps:
            return encoded, self.decode_latent(encoded)
        from . import code_search  # it rounds with this module's quantize_latent, so it imports this module

        candidates, searched = [encoded], encoded
        if search_steps:
            keep_at = code_search.kept_steps(search_steps)
            searched, kept = self.search_codes(features, bounded, search_steps, keep_at=keep_at)
            candidates += [*kept, searched]
        if rounding_steps:
            candidates.append(self.round_codes(features, bounded, rounding_steps))
        if move_steps:
            candidates.append(self.move_codes(features, searched, move_steps))
        return self.closest_codes(spec, candidates)

    def closest_codes(self, spec: Specification, candidates: list[np.ndarray]) -> tuple[np.ndarray, DecodedPattern]:
        """Of several codes (T, d) of one pattern, the codes whose repaired decoding comes closest to `spec`
        (`ReconstructionScores.rank`: validity, panel and edge counts and stitches before Panel L2), and that
        decoding; the first of equals. The search lowers the decoder's training loss, which does not see every
        repair: on 2 of 268 validation patterns its codes decoded with a panel fewer."""
        distinct = [c for k, c in enumerate(candidates) if not any(np.array_equal(c, b) for b in candidates[:k])]
        decoded = [self.decode_latent(codes) for codes in distinct]
        ranks = []
        for pattern in decoded:
            scores = ReconstructionScores()
            scores.add(spec, pattern.specification, pattern.valid)
            ranks.append(scores.rank())
        best = max(range(len(distinct)), key=lambda k: (ranks[k], -k))
        return distinct[best], decoded[best]

    def check_search(self, steps: int, rounding_steps: int = 0, move_steps: int = 0) -> None:
        """Raise ValueError for a negative step count (of the search, of `round_codes` or of `move_codes`),
        ModelUnavailable where any is asked of an entry without the decoder's gradient: before a request or a command
        starts its work."""
        counts = (("search", steps), ("rounding", rounding_steps), ("move", move_steps))
        for name, count in counts:
            if count < 0:
                raise ValueError(f"{name} steps must be 0 or more, not {count}")
        if any(count for _, count in counts) and self.gradient is None:
            raise self._missing_gradient()

    def _missing_gradient(self) -> ModelUnavailable:
        return ModelUnavailable(f"{self.name} {self.version} has no decoder gradient to search codes with: search 0 "
                                "steps, or run sewingldm export ae --gradient")

    def search_codes(self, edge_features: np.ndarray, bounded: np.ndarray, steps: int,
                     keep_at: tuple[int, ...] = ()) -> tuple[np.ndarray, list[np.ndarray]]:
        """Raw features (R, 29) of a pattern and the encoder's bounded latent of it (T, d) -> the codes (T, d) of
        least reconstruction loss that `steps` steps of `code_search.search_codes` find, and the least-loss codes
        after each step of `keep_at`."""
        from . import code_search  # it rounds with this module's quantize_latent, so it imports this module

        codes, _, kept = code_search.search_codes(self.loss_gradient(edge_features), bounded, self.levels, steps, keep_at=keep_at)
        return codes, kept

    def round_codes(self, edge_features: np.ndarray, bounded: np.ndarray, steps: int) -> np.ndarray:
        """Raw features (R, 29) of a pattern and the encoder's bounded latent of it (T, d) -> the codes (T, d) that
        `code_search.round_in_stages` puts on the grid in `steps` steps of the decoder's gradient."""
        from . import code_search

        return code_search.round_in_stages(self.loss_gradient(edge_features), bounded, self.levels, steps)

    def move_codes(self, edge_features: np.ndarray, codes: np.ndarray, steps: int) -> np.ndarray:
        """Raw features (R, 29) of a pattern and codes (T, d) on the grid -> the codes (T, d) that
        `code_search.descend_by_moves` reaches from them in `steps` scored moves of one value by one level."""
        from . import code_search

        return code_search.descend_by_moves(self.loss_gradient(edge_features), codes, self.levels, steps)[0]

    def loss_gradient(self, edge_features: np.ndarray):
        """The decoder's reconstruction loss of one pattern's raw features (R, 29), as a function of codes (T, d) ->
        (d loss / d codes (T, d), loss): what the code searches step with."""
        if self.gradient is None:
            raise self._missing_gradient()
        target = standardize(np.asarray(edge_features, dtype=np.float64), self.stats).astype(np.float32)[None]

        def gradient(codes: np.ndarray) -> tuple[np.ndarray, float]:
            grad, loss = self.gradient.run(None, {"codes": np.asarray(codes, dtype=np.float32)[None], "target": target})
            return grad[0], float(loss[0])

        return gradient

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

    def reconstruct(self, spec: Specification, search_steps: int = 0, rounding_steps: int = 0,
                    move_steps: int = 0) -> DecodedPattern:
        return self.encode_and_decode(spec, search_steps, rounding_steps, move_steps)[1]
