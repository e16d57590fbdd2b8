"""Export of a trained DiT checkpoint to ONNX (`service/models/dit_denoiser.onnx`) with its manifest entry.

The denoiser is one call: (latent, timestep, text_features, text_mask[, sketch, sketch_present, body]) -> v.
The parity check samples the same seed with the torch model and with the ONNX session through the one numpy
sampler (`service.inference.pipeline.guided_sample`) and compares the final latents.
"""

from __future__ import annotations

import datetime
from pathlib import Path

import numpy as np
import torch

from model_export.diffusion.model import DiTConfig, PatternDiT, count_flops_per_step
from service.conditions.sketch import SKETCH_SIZE
from service.inference.models import MODEL_DIR, sha256_of, set_model_entry
from service.inference.pipeline import DIFFUSION, guided_sample, initial_noise
from service.pattern.representation import NUM_SLOTS

DENOISER_FILE = "dit_denoiser.onnx"
TEXT_INPUTS = ["latent", "timestep", "text_features", "text_mask"]
CONDITION_INPUTS = ["sketch", "sketch_present", "body"]


def load_checkpoint(path: str | Path) -> tuple[PatternDiT, dict]:
    ckpt = torch.load(path, map_location="cpu", weights_only=False)
    model = PatternDiT(DiTConfig(**ckpt["model_config"]))
    model.load_state_dict(ckpt["model"])
    return model.eval(), ckpt


def example_inputs(model: PatternDiT, batch: int = 2, tokens: int = 12) -> tuple[torch.Tensor, ...]:
    inputs = [torch.randn(batch, NUM_SLOTS, model.cfg.slot_values), torch.full((batch,), 500, dtype=torch.int64),
              torch.randn(batch, tokens, 384), torch.ones(batch, tokens, dtype=torch.bool)]
    if model.cfg.with_conditions:
        inputs += [torch.rand(batch, 2, SKETCH_SIZE, SKETCH_SIZE), torch.ones(batch), torch.randn(batch, 26)]
    return tuple(inputs)


def export_denoiser(model: PatternDiT, path: str | Path) -> list[str]:
    names = TEXT_INPUTS + (CONDITION_INPUTS if model.cfg.with_conditions else [])
    dynamic = {name: {0: "batch"} for name in names + ["v"]}
    dynamic["text_features"][1] = "tokens"
    dynamic["text_mask"][1] = "tokens"
    with torch.no_grad():
        torch.onnx.export(model, example_inputs(model), str(path), input_names=names, output_names=["v"],
                          dynamic_axes=dynamic, opset_version=17, dynamo=False)
    return names


class TorchDenoiser:
    """The torch model behind the sampler's `denoiser(x, t, feeds)` interface (the parity reference)."""

    def __init__(self, model: PatternDiT, names: list[str]):
        self.model, self.names = model, names

    @torch.no_grad()
    def __call__(self, x: np.ndarray, t: np.ndarray, feeds: dict[str, np.ndarray]) -> np.ndarray:
        args = [torch.from_numpy(x), torch.from_numpy(t)] + [torch.from_numpy(np.ascontiguousarray(feeds[n])) for n in self.names[2:]]
        return self.model(*args).numpy()


class OnnxDenoiser:
    def __init__(self, path: str | Path):
        import onnxruntime as ort

        self.session = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])

    def __call__(self, x: np.ndarray, t: np.ndarray, feeds: dict[str, np.ndarray]) -> np.ndarray:
        return self.session.run(None, {"latent": x, "timestep": t, **feeds})[0]


def parity_feeds(model: PatternDiT, seed: int = 0) -> tuple[dict, dict]:
    rng = np.random.default_rng(seed)
    conditional = {"text_features": rng.standard_normal((1, 9, 384)).astype(np.float32), "text_mask": np.array([[True] * 7 + [False] * 2])}
    unconditional = {"text_features": rng.standard_normal((1, 9, 384)).astype(np.float32), "text_mask": np.array([[True] * 2 + [False] * 7])}
    if model.cfg.with_conditions:
        sketch = (rng.random((1, 2, SKETCH_SIZE, SKETCH_SIZE)) > 0.9).astype(np.float32)
        body = rng.standard_normal((1, 26)).astype(np.float32)
        conditional.update(sketch=sketch, sketch_present=np.ones(1, np.float32), body=body)
        unconditional.update(sketch=np.zeros_like(sketch), sketch_present=np.zeros(1, np.float32), body=body)
    return conditional, unconditional


def sampler_parity(model: PatternDiT, onnx_path: str | Path, names: list[str], steps: int = 12, guidance: float = 3.0) -> float:
    """Max |torch - onnx| of the sampled latent (scaled units) for one seed, through the numpy sampler."""
    conditional, unconditional = parity_feeds(model)
    noise = initial_noise(7, 0, 0, (NUM_SLOTS, model.cfg.slot_values))[None]
    a = guided_sample(TorchDenoiser(model, names), noise, conditional, unconditional, steps, guidance)
    b = guided_sample(OnnxDenoiser(onnx_path), noise, conditional, unconditional, steps, guidance)
    return float(np.abs(a - b).max())


def export_diffusion(ckpt_path: str | Path, model_dir: str | Path = MODEL_DIR, version: str = "1.0.0", metrics: dict | None = None) -> dict:
    model, ckpt = load_checkpoint(ckpt_path)
    torch.backends.mha.set_fastpath_enabled(False)
    path = Path(model_dir) / DENOISER_FILE
    names = export_denoiser(model, path)
    parity = sampler_parity(model, path, names)
    cfg = ckpt["config"]
    latent_space = ckpt.get("latent_space")
    if latent_space is None:  # checkpoints before session 9 did not record it: all were trained on the 1.x encoder
        from service.inference.autoencoder import PatternAutoEncoderRuntime, latent_space_of

        latent_space = latent_space_of(PatternAutoEncoderRuntime(model_dir, reference=True))
    entry = {
        "name": DIFFUSION,
        "version": version,
        "exported": datetime.date.today().isoformat(),
        "files": {"denoiser": {"path": DENOISER_FILE, "sha256": sha256_of(path)}},
        "conditions": ["text"] + (["sketch", "body"] if model.cfg.with_conditions else []),
        "prediction": "v",
        "schedule": "cosine, 1000 steps; DDIM trailing",
        "latent_scale": float(ckpt["latent_scale"]),
        "latent_space": latent_space,
        "clip_x0": 1.0,
        "model_config": model.cfg.to_dict(),
        "flops_per_call": count_flops_per_step(model.cfg),
        "training": {
            "step": cfg["step"], "steps": ckpt["step"], "dataset_dir": cfg["dataset_dir"],
            "train_patterns": len(ckpt["train_ids"]), "batch_size": cfg["batch_size"],
            "learning_rate": cfg["learning_rate"], "text_drop": cfg["text_drop"], "sketch_drop": cfg["sketch_drop"],
            "final_train_loss": ckpt["history"]["train_loss"][-1], "final_val_loss": ckpt["history"]["val_loss"][-1],
        },
        "parity_max_abs": parity,
        "metrics": metrics or {},
    }
    set_model_entry(DIFFUSION, entry, model_dir)
    return entry
