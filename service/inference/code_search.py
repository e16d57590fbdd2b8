"""Search for the codes that the decoder turns back into a pattern most precisely (numpy; no torch).

The encoder's codes are a guess made in one pass. Given the pattern itself, as /encode and reconstruction are, the
codes can be improved against the decoder's own error: Adam steps on the pre-quantization latent z, through the
rounding straight (codes = round(n tanh z) / n; d codes / d z taken as d tanh z / d z), with the decoder's gradient
from its ONNX graph (written by `sewingldm export ae`). Every step's codes are scored on the way (the gradient graph
returns the loss too), and the best codes seen are kept: the encoder's own codes are the first scored, so a search
never returns worse codes than the encoder by that loss.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .autoencoder import quantize_latent

# `sewingldm reconstruct` and `sewingldm evaluate ae`, unless asked otherwise (docs/results.md, session 26). /encode
# searches only when asked (`search_steps`): each step costs about 15 ms, and /encode answers within 10 ms.
OFFLINE_SEARCH_STEPS = 50
MAX_SEARCH_STEPS = 200
LEARNING_RATE = 0.05  # on z; a code moves one level after a few steps of a steady gradient
BETAS = (0.9, 0.999)
EPSILON = 1e-8
BOUND = 1.0 - 1e-6  # |tanh z| below 1, so that z = atanh(bounded) is finite

# gradient(codes (T, d) float32) -> (d loss / d codes (T, d), loss)
GradientFn = Callable[[np.ndarray], tuple[np.ndarray, float]]


def quantize(z: np.ndarray, levels: int) -> np.ndarray:
    """round(n tanh z) / n: the codes of a pre-quantization latent (T, d), the runtime's FSQ rounding of tanh z."""
    return quantize_latent(np.tanh(z), levels).astype(np.float32)


def search_codes(gradient: GradientFn, bounded: np.ndarray, levels: int, steps: int,
                 learning_rate: float = LEARNING_RATE, keep_at: tuple[int, ...] = ()) -> tuple[np.ndarray, list[float], list[np.ndarray]]:
    """Start at the encoder's bounded latent (T, d) in [-1, 1] and take `steps` Adam steps. Returns the codes of least
    loss among the steps + 1 scored, the loss of each scored step (the first is the encoder's), and for each step k
    of `keep_at` the codes of least loss among the first k + 1 scored (candidates that a caller can judge otherwise)."""
    z = np.arctanh(np.clip(np.asarray(bounded, dtype=np.float64), -BOUND, BOUND))  # (T, d)
    first, second = np.zeros_like(z), np.zeros_like(z)  # Adam's moment estimates
    best_codes, losses, kept = None, [], {}
    for step in range(steps + 1):
        codes = quantize(z, levels)
        grad_codes, loss = gradient(codes)
        losses.append(float(loss))
        if best_codes is None or loss < min(losses[:-1]):
            best_codes = codes
        if step in keep_at:
            kept[step] = best_codes
        if step == steps:
            break
        grad_z = np.asarray(grad_codes, dtype=np.float64) * (1.0 - np.tanh(z) ** 2)  # straight through the rounding
        first = BETAS[0] * first + (1 - BETAS[0]) * grad_z
        second = BETAS[1] * second + (1 - BETAS[1]) * grad_z ** 2
        corrected_first = first / (1 - BETAS[0] ** (step + 1))
        corrected_second = second / (1 - BETAS[1] ** (step + 1))
        z = z - learning_rate * corrected_first / (np.sqrt(corrected_second) + EPSILON)
    return best_codes, losses, [kept.get(k, best_codes) for k in keep_at]
