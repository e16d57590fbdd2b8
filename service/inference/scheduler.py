"""The diffusion schedule and the DDIM sampler step: pure numpy arithmetic over timesteps (diffusers style).

Training (torch) and sampling (here, numpy) use these same arrays, so that a model trained on
`alphas_cumprod` is sampled with exactly it. The model predicts v = sqrt(a) * eps - sqrt(1 - a) * x0
(v-prediction, Salimans & Ho 2022), which keeps few-step DDIM sampling well-conditioned at both ends.
"""

from __future__ import annotations

import numpy as np

TRAIN_TIMESTEPS = 1000


def cosine_alphas_cumprod(timesteps: int = TRAIN_TIMESTEPS, s: float = 0.008) -> np.ndarray:
    """abar_t for t = 0..T-1 of the cosine schedule (Nichol & Dhariwal 2021), float64 (T,)."""
    t = np.arange(timesteps + 1, dtype=np.float64) / timesteps
    f = np.cos((t + s) / (1 + s) * np.pi / 2) ** 2
    betas = np.clip(1.0 - f[1:] / f[:-1], 0.0, 0.999)
    return np.cumprod(1.0 - betas)


def v_target(x0: np.ndarray, noise: np.ndarray, abar: np.ndarray) -> np.ndarray:
    """v for clean x0, noise and abar (broadcast over the batch)."""
    return np.sqrt(abar) * noise - np.sqrt(1.0 - abar) * x0


class DDIMScheduler:
    """Deterministic DDIM (eta = 0) over `steps` timesteps with trailing spacing (t = T-1 is always sampled)."""

    def __init__(self, steps: int, alphas_cumprod: np.ndarray | None = None, clip_x0: float | None = None):
        self.alphas_cumprod = cosine_alphas_cumprod() if alphas_cumprod is None else np.asarray(alphas_cumprod)
        total = len(self.alphas_cumprod)
        if not 1 <= steps <= total:
            raise ValueError(f"steps must be in 1..{total}, not {steps}")
        # Trailing spacing: T-1, ..., down to about T/steps - 1 (Lin et al. 2024, "Common diffusion noise
        # schedules and sample steps are flawed"): the first step starts from pure noise.
        self.timesteps = np.round(np.arange(total, 0, -total / steps)).astype(np.int64) - 1  # (steps,)
        self.clip_x0 = clip_x0

    def step(self, v: np.ndarray, index: int, x: np.ndarray, known_x0: np.ndarray | None = None,
             known: np.ndarray | None = None) -> np.ndarray:
        """One update x_t -> x_{t_prev} from the model's v at self.timesteps[index].

        known (broadcast to x, bool) with known_x0: values whose clean value is given. Their x0 is replaced by it
        before the update (inpainting by replacement, as in Song et al. 2021's imputation): they land on it at the
        last step, and the model sees them there at every step, so the rest is sampled around them."""
        t = self.timesteps[index]
        abar = self.alphas_cumprod[t]
        abar_prev = self.alphas_cumprod[self.timesteps[index + 1]] if index + 1 < len(self.timesteps) else 1.0
        x0 = np.sqrt(abar) * x - np.sqrt(1.0 - abar) * v
        if self.clip_x0 is not None:
            x0 = np.clip(x0, -self.clip_x0, self.clip_x0)
        if known is not None:
            x0 = np.where(known, known_x0, x0)
        eps = (x - np.sqrt(abar) * x0) / np.sqrt(1.0 - abar)
        return np.sqrt(abar_prev) * x0 + np.sqrt(1.0 - abar_prev) * eps
