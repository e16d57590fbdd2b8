"""A training checkpoint rebuilt from an installed ONNX export of the denoiser.

Checkpoints live in `runs/`, which is never committed and is lost with its machine; the ONNX files are committed.
Every weight of the DiT is in the exported graphs, under its own name or, where the exporter folded it, as an
anonymous initializer (a Linear's weight becomes `onnx::MatMul_N`, its transpose; a per-block table gets a leading
axis). Which parameter each initializer holds is found by exporting a model of the same configuration whose
parameters are all distinct random values and matching the two exports' initializers by value, name for name (the
exporter names anonymous tensors deterministically for the same code and torch). The rebuilt model is then checked
against the installed graphs through the sampler, so a mismatch cannot pass unnoticed.

    sewingldm export diffusion --recover-to runs/dit2_cond_recovered.pt   # from service/models (or --model-dir)
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import onnx
import onnx.numpy_helper
import torch

from model_export.diffusion.export import CONTEXT_FILE, DENOISER_FILE, TEXT_INPUTS, CONDITION_INPUTS, TorchDenoiser, export_split_denoiser, sampling_gap
from model_export.diffusion.model import DiTConfig, PatternDiT
from service.inference.models import model_entry
from service.inference.pipeline import DIFFUSION, DenoiserSessions
from service.pattern.representation import NUM_SLOTS

RECOVERY_TOLERANCE = 1e-4  # max |torch - ONNX| of the sampled latent for a rebuilt model to be accepted


class RecoveryError(RuntimeError):
    """The installed export cannot be mapped back onto the model's parameters."""


def graph_initializers(model_dir: str | Path) -> dict[str, np.ndarray]:
    """Every initializer of the split export in `model_dir` (context and step graphs), by name."""
    values: dict[str, np.ndarray] = {}
    for name in (CONTEXT_FILE, DENOISER_FILE):
        path = Path(model_dir) / name
        if path.exists():
            for tensor in onnx.load(str(path)).graph.initializer:
                values[tensor.name] = onnx.numpy_helper.to_array(tensor)
    return values


def _placement(value: np.ndarray, parameter: np.ndarray) -> str | None:
    """How an initializer holds a parameter: 'same' (maybe with leading unit axes), 'transposed', or None."""
    if value.size != parameter.size:
        return None
    if np.array_equal(value.reshape(-1), parameter.reshape(-1)) and value.squeeze().shape == parameter.squeeze().shape:
        return "same"
    if parameter.ndim == 2 and value.shape == parameter.T.shape and np.array_equal(value, parameter.T):
        return "transposed"
    return None


def initializer_map(cfg: DiTConfig, seed: int = 0) -> dict[str, tuple[str, str]]:
    """initializer name -> (parameter name, placement) for exports of this configuration."""
    model = PatternDiT(DiTConfig(**cfg.to_dict())).eval()
    generator = torch.Generator().manual_seed(seed)
    with torch.no_grad():
        for p in model.parameters():  # distinct values everywhere: zero-initialised layers would match each other
            p.copy_(torch.randn(p.shape, generator=generator))
    parameters = {name: p.detach().numpy() for name, p in model.named_parameters()}
    with tempfile.TemporaryDirectory() as tmp:
        export_split_denoiser(model, tmp)
        exported = graph_initializers(tmp)
    by_size: dict[int, list[str]] = {}
    for name, value in parameters.items():
        by_size.setdefault(value.size, []).append(name)
    mapping: dict[str, tuple[str, str]] = {}
    for init_name, value in exported.items():
        if not np.issubdtype(value.dtype, np.floating) or value.size < 2:
            continue  # shapes, axes and scalar constants of the graph, not weights
        for name in by_size.get(value.size, []):
            placement = _placement(value, parameters[name])
            if placement is not None:
                mapping[init_name] = (name, placement)
                break
    missing = sorted(set(parameters) - {name for name, _ in mapping.values()})
    if missing:
        raise RecoveryError(f"these parameters are not initializers of the export (folded into others?): {missing[:8]}")
    return mapping


def recover_model(model_dir: str | Path) -> tuple[PatternDiT, dict, float]:
    """(the installed denoiser as a torch model, its manifest entry, the sampler gap torch vs the installed graphs)."""
    entry = model_entry(DIFFUSION, model_dir)
    cfg = DiTConfig(**entry["model_config"])
    mapping = initializer_map(cfg)
    installed = graph_initializers(model_dir)
    model = PatternDiT(DiTConfig(**cfg.to_dict())).eval()
    parameters = dict(model.named_parameters())
    with torch.no_grad():
        for init_name, (name, placement) in mapping.items():
            if init_name not in installed:
                raise RecoveryError(f"{init_name} ({name}) is not in the installed export: was it made by other code?")
            value = installed[init_name]
            if value.size != parameters[name].numel():
                raise RecoveryError(f"{init_name} holds {value.shape} in the installed export, {name} is {tuple(parameters[name].shape)}: "
                                    "the manifest's model_config is not the architecture of its files")
            value = value.T if placement == "transposed" else value.reshape(parameters[name].shape)
            parameters[name].copy_(torch.from_numpy(np.array(value, dtype=np.float32)))  # a writable copy
    names = TEXT_INPUTS + (CONDITION_INPUTS if cfg.with_conditions else [])
    gap = sampling_gap(TorchDenoiser(model, names), DenoiserSessions(Path(model_dir) / DENOISER_FILE, Path(model_dir) / CONTEXT_FILE),
                       cfg.with_conditions, (NUM_SLOTS, cfg.slot_values))
    if not gap <= RECOVERY_TOLERANCE:
        raise RecoveryError(f"the rebuilt model samples {gap:.2e} away from the installed graphs (tolerance {RECOVERY_TOLERANCE:.0e})")
    return model, entry, gap


def recover_checkpoint(model_dir: str | Path, out_path: str | Path) -> dict:
    """Write a checkpoint of the installed denoiser that `train diffusion` takes as `init_from` (step 2 then
    continues with a fresh optimizer and schedule). Returns what was written, less the weights."""
    model, entry, gap = recover_model(model_dir)
    ckpt = {
        "model": model.state_dict(),
        "model_config": model.cfg.to_dict(),
        "latent_scale": float(entry["latent_scale"]),
        "latent_space": entry.get("latent_space"),
        "step": 0,
        "history": {"step": [], "train_loss": [], "val_loss": []},
        "recovered_from": {"model_dir": str(model_dir), "version": entry["version"],
                           "files": {role: item["sha256"] for role, item in entry["files"].items()}, "sampler_gap": gap},
    }
    Path(out_path).parent.mkdir(parents=True, exist_ok=True)
    torch.save(ckpt, out_path)
    return {k: v for k, v in ckpt.items() if k != "model"}
