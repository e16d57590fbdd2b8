"""Export of a trained DiT checkpoint to ONNX with its manifest entry.

The denoiser is exported as one graph: (latent, timestep, text_features, text_mask[, sketch, sketch_present,
body]) -> v, then split (`split.py`) into the per-request context graph (`dit_context.onnx`) and the per-step
graph (`dit_denoiser.onnx`) that the service runs. The parity check samples the same seed with the torch model
and with the two ONNX sessions through the one numpy sampler (`service.inference.pipeline.guided_sample`) and
compares the final latents.
"""

from __future__ import annotations

import datetime
import shutil
import tempfile
from pathlib import Path

import numpy as np
import torch

from model_export.diffusion.model import DiTConfig, PatternDiT, count_flops
from model_export.diffusion.split import split_denoiser
from service.conditions.sketch import SKETCH_SIZE
from service.inference.models import MODEL_DIR, model_entry, sha256_of, set_model_entry
from service.inference.pipeline import DIFFUSION, DenoiserSessions, guided_sample, initial_noise
from service.pattern.representation import NUM_SLOTS

DENOISER_FILE = "dit_denoiser.onnx"  # the per-step graph
CONTEXT_FILE = "dit_context.onnx"  # the per-request graph of the conditions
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
    """The whole denoiser as one ONNX graph at `path`; returns its input names."""
    names = TEXT_INPUTS + (CONDITION_INPUTS if model.cfg.with_conditions else [])
    dynamic = {name: {0: "batch"} for name in names + ["v"]}
    dynamic["text_features"][1] = "tokens"
    dynamic["text_mask"][1] = "tokens"
    torch.backends.mha.set_fastpath_enabled(False)  # every export traces the plain attention path
    with torch.no_grad():
        torch.onnx.export(model, example_inputs(model), str(path), input_names=names, output_names=["v"],
                          dynamic_axes=dynamic, opset_version=17, dynamo=False)
    return names


def export_split_denoiser(model: PatternDiT, model_dir: str | Path) -> list[str]:
    """The context and step graphs into `model_dir` (CONTEXT_FILE, DENOISER_FILE); returns the whole graph's inputs."""
    with tempfile.TemporaryDirectory() as tmp:
        whole = Path(tmp) / "dit_whole.onnx"
        names = export_denoiser(model, whole)
        split_denoiser(whole, Path(model_dir) / CONTEXT_FILE, Path(model_dir) / DENOISER_FILE)
    return names


def split_files(model_dir: str | Path) -> dict:
    """The manifest's `files` of a split export in `model_dir`: each graph's path and sha256."""
    return {role: {"path": name, "sha256": sha256_of(Path(model_dir) / name)}
            for role, name in (("context", CONTEXT_FILE), ("denoiser", DENOISER_FILE))}


class TorchDenoiser:
    """The torch model behind the sampler's `prepare(feeds)` / `denoiser(x, t, prepared)` interface (the parity reference)."""

    def __init__(self, model: PatternDiT, names: list[str]):
        self.model, self.names = model, names

    def prepare(self, feeds: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        return feeds  # the whole model takes the conditions at every call

    @torch.no_grad()
    def __call__(self, x: np.ndarray, t: np.ndarray, feeds: dict[str, np.ndarray]) -> np.ndarray:
        args = [torch.from_numpy(x), torch.from_numpy(t)] + [torch.from_numpy(np.ascontiguousarray(feeds[n])) for n in self.names[2:]]
        return self.model(*args).numpy()


def parity_feeds(with_conditions: bool, seed: int = 0) -> tuple[dict, dict]:
    rng = np.random.default_rng(seed)
    conditional = {"text_features": rng.standard_normal((1, 9, 384)).astype(np.float32), "text_mask": np.array([[True] * 7 + [False] * 2])}
    unconditional = {"text_features": rng.standard_normal((1, 9, 384)).astype(np.float32), "text_mask": np.array([[True] * 2 + [False] * 7])}
    if with_conditions:
        sketch = (rng.random((1, 2, SKETCH_SIZE, SKETCH_SIZE)) > 0.9).astype(np.float32)
        body = rng.standard_normal((1, 26)).astype(np.float32)
        conditional.update(sketch=sketch, sketch_present=np.ones(1, np.float32), body=body)
        unconditional.update(sketch=np.zeros_like(sketch), sketch_present=np.zeros(1, np.float32), body=body)
    return conditional, unconditional


def sampling_gap(reference, candidate, with_conditions: bool, token_shape: tuple[int, int], steps: int = 12,
                 guidance: float = 3.0) -> float:
    """Max |reference - candidate| of the latent (scaled units) that the numpy sampler draws for one seed with
    each of two denoisers (torch or ONNX, whole or split graphs)."""
    conditional, unconditional = parity_feeds(with_conditions)
    noise = initial_noise(7, 0, 0, token_shape)[None]
    a = guided_sample(reference, noise, conditional, unconditional, steps, guidance)
    b = guided_sample(candidate, noise, conditional, unconditional, steps, guidance)
    return float(np.abs(a - b).max())


def sampler_parity(model: PatternDiT, model_dir: str | Path, names: list[str], steps: int = 12) -> float:
    """torch against the split ONNX pair in `model_dir`, as the service runs it."""
    onnx_sessions = DenoiserSessions(Path(model_dir) / DENOISER_FILE, Path(model_dir) / CONTEXT_FILE)
    return sampling_gap(TorchDenoiser(model, names), onnx_sessions, model.cfg.with_conditions,
                        (NUM_SLOTS, model.cfg.slot_values), steps)


def split_installed(model_dir: str | Path = MODEL_DIR, version: str | None = None) -> dict:
    """An installed whole-graph denoiser (exports before session 14) split in place into its context and step
    graphs, without a checkpoint: the weights and the arithmetic stay, the files and the sampler's cost change."""
    model_dir = Path(model_dir)
    entry = model_entry(DIFFUSION, model_dir)
    if "context" in entry["files"]:
        raise ValueError(f"{DIFFUSION} {entry['version']} in {model_dir} is split already")
    cfg = DiTConfig(**entry["model_config"])
    with tempfile.TemporaryDirectory() as tmp:
        whole_path = Path(tmp) / "dit_whole.onnx"
        shutil.copyfile(model_dir / entry["files"]["denoiser"]["path"], whole_path)
        split_denoiser(whole_path, model_dir / CONTEXT_FILE, model_dir / DENOISER_FILE)
        whole = DenoiserSessions(whole_path)
        parity = sampling_gap(whole, DenoiserSessions(model_dir / DENOISER_FILE, model_dir / CONTEXT_FILE),
                              cfg.with_conditions, whole.token_shape)
    entry = {**entry, "version": version or entry["version"], "split": datetime.date.today().isoformat(),
             "files": split_files(model_dir),
             "flops": count_flops(cfg), "split_parity_max_abs": parity}
    entry.pop("flops_per_call", None)
    set_model_entry(DIFFUSION, entry, model_dir)
    return entry


def export_diffusion(ckpt_path: str | Path, model_dir: str | Path = MODEL_DIR, version: str = "1.0.0", metrics: dict | None = None) -> dict:
    model, ckpt = load_checkpoint(ckpt_path)
    names = export_split_denoiser(model, model_dir)
    parity = sampler_parity(model, model_dir, names)
    cfg = ckpt["config"]
    latent_space = ckpt.get("latent_space")
    if latent_space is None:  # checkpoints before session 9 did not record it: all were trained on the 1.x encoder
        from service.inference.autoencoder import PatternAutoEncoderRuntime, latent_space_of

        latent_space = latent_space_of(PatternAutoEncoderRuntime(model_dir, reference=True))
    entry = {
        "name": DIFFUSION,
        "version": version,
        "exported": datetime.date.today().isoformat(),
        "files": split_files(model_dir),
        "conditions": ["text"] + (["sketch", "body"] if model.cfg.with_conditions else []),
        "prediction": "v",
        "schedule": "cosine, 1000 steps; DDIM trailing",
        "latent_scale": float(ckpt["latent_scale"]),
        "latent_space": latent_space,
        "clip_x0": 1.0,
        "model_config": model.cfg.to_dict(),
        "flops": count_flops(model.cfg),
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
