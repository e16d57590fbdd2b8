"""The text condition at run time: a prompt -> all-MiniLM-L6-v2 token features (tokens, 384), no torch.

    text_encoder.onnx: input_ids (B, L) int64, attention_mask (B, L) int64 -> token_features (B, L, 384)
The tokenizer is the model's own `tokenizer.json` (lower-cased WordPiece, [CLS] ... [SEP]), truncated to
TEXT_TOKENS; we pad each batch only to its longest prompt (the file's default pads every prompt to 128).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .models import MODEL_DIR, model_entry, session_options

TEXT_ENCODER = "text-encoder"
TEXT_TOKENS = 128  # all-MiniLM-L6-v2 was trained on at most 128 word pieces
TEXT_WIDTH = 384


def load_tokenizer(path: str | Path, max_tokens: int = TEXT_TOKENS):
    """The WordPiece tokenizer, truncating to `max_tokens` and padding to the batch's longest prompt."""
    from tokenizers import Tokenizer

    tokenizer = Tokenizer.from_file(str(path))
    tokenizer.enable_truncation(max_length=max_tokens)
    tokenizer.enable_padding(pad_id=0, pad_token="[PAD]")
    return tokenizer


def tokenize(tokenizer, prompts: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """Prompts -> (input_ids (B, L) int64, attention_mask (B, L) int64), L = the longest prompt's length."""
    encodings = tokenizer.encode_batch(list(prompts))
    input_ids = np.array([e.ids for e in encodings], dtype=np.int64)  # (B, L)
    attention_mask = np.array([e.attention_mask for e in encodings], dtype=np.int64)  # (B, L)
    return input_ids, attention_mask


class TextEncoderRuntime:
    """onnxruntime session of the committed text encoder and its tokenizer."""

    def __init__(self, model_dir: str | Path = MODEL_DIR, threads: int | None = None):
        import onnxruntime as ort

        self.entry = model_entry(TEXT_ENCODER, model_dir)
        files = self.entry["files"]
        self.session = ort.InferenceSession(
            str(Path(model_dir) / files["model"]["path"]), session_options(threads), providers=["CPUExecutionProvider"]
        )
        self.tokenizer = load_tokenizer(Path(model_dir) / files["tokenizer"]["path"])

    @property
    def version(self) -> str:
        return self.entry["version"]

    def encode(self, prompts: list[str]) -> tuple[np.ndarray, np.ndarray]:
        """Prompts -> (token_features (B, L, 384) float32, attention_mask (B, L) bool)."""
        input_ids, attention_mask = tokenize(self.tokenizer, prompts)
        features = self.session.run(None, {"input_ids": input_ids, "attention_mask": attention_mask})[0]
        return features.astype(np.float32), attention_mask.astype(bool)
