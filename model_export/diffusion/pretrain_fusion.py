"""Pretraining of step 2's sketch-body fusion on sketch -> clean latent, before the denoiser sees it.

    sewingldm train fusion --config model_export/configs/fusion_pretrain_r4f.yaml

Through the diffusion loss, a new fusion learns slowly what a sketch shows: after 1,257 + 1,100 steps of step 2
(generators 1.6.0 and its continuation) the sketch lowered validation v-MSE by 0.0006 of 0.058, and F_bs predicted
the slot latents only 26% better than their per-slot mean (docs/results.md, session 19). Here the fusion alone, with
the linear head of `sketch_latent_weight`, regresses each slot's clean latent x_0 from the front and back sketches
and the body:

    sketch (B, 2, 128, 128), body (B, 26) -> F_bs (B, 39, D) -> head -> x_0 (B, 39, S)

No denoiser runs, so a step costs a fraction of step 2's. Step 2 then starts its fusion and head from this
checkpoint (`fusion_from`), with the same fusion options in `model_overrides`. The fusion is made for one step-1
model (`init_from`): its width and heads, and its latent scale, which x_0 is divided by here as in step 2.
`out_dir/ckpt.pt` holds the fusion (under the step-2 model's `fusion.` names), the head, optimizer, step and
history; a rerun resumes.
"""

from __future__ import annotations

import signal
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from model_export.data import config_from_file
from model_export.diffusion.data import DiffusionData, prepare_diffusion_data
from model_export.diffusion.model import FUSION_SHAPE, DiTConfig, PatternDiT
from model_export.diffusion.train import learning_rate, plot_history, sketch_and_body


@dataclass
class FusionPretrainConfig:
    dataset_dir: str = "runs/dataset6"
    model_dir: str = "service/models"
    out_dir: str = "runs/fusion_pretrain"
    init_from: str = ""  # the step-1 checkpoint the fusion is made for (its width, heads and latent scale)
    # FUSION_SHAPE fields only (the residual projection is step 2's); step 2 must set the same
    model_overrides: dict = field(default_factory=dict)
    batch_size: int = 128
    learning_rate: float = 1e-3
    min_learning_rate: float = 2e-5
    weight_decay: float = 0.01
    warmup_steps: int = 100
    max_steps: int = 4000
    max_minutes: float = 30.0
    eval_interval: int = 250
    threads: int = 2
    seed: int = 0
    limit_samples: int = 0
    plot_path: str = ""

    @classmethod
    def from_file(cls, path: str | Path) -> "FusionPretrainConfig":
        return config_from_file(cls, path)


def fusion_model_config(cfg: FusionPretrainConfig, step1: dict) -> DiTConfig:
    """The step-2 model config of `step1`'s checkpoint with this fusion's options."""
    other = sorted(set(cfg.model_overrides) - set(FUSION_SHAPE))
    if other:
        raise ValueError(f"model_overrides {other}: the fusion's pretraining takes only {list(FUSION_SHAPE)}")
    if step1["model_config"].get("with_conditions"):
        raise ValueError(f"init_from: {cfg.init_from} is a step-2 checkpoint; the fusion is pretrained for a step-1 model")
    model_cfg = DiTConfig(**{**step1["model_config"], **cfg.model_overrides, "with_conditions": True, "residual_projection": False})
    return model_cfg


class LatentBatches:
    """Training batches of (sketch, body) -> x_0: one of each sample's sketch variants, its body, its latent / scale."""

    def __init__(self, data: DiffusionData, latent_scale: float):
        self.data, self.scale = data, latent_scale

    def batch(self, rows: np.ndarray, variant: np.ndarray) -> tuple[dict[str, torch.Tensor], torch.Tensor]:
        inputs = {**sketch_and_body(self.data, rows, variant), "sketch_present": torch.ones(len(rows))}
        return inputs, torch.from_numpy(self.data.latents[rows] / self.scale)  # (B, 39, S)


@torch.no_grad()
def validation_mse(fusion: torch.nn.Module, head: torch.nn.Module, batches: LatentBatches, rows: np.ndarray) -> float:
    """x_0 MSE on the validation rows, each from its first sketch variant (comparable between evaluations)."""
    fusion.eval()
    total = 0.0
    for start in range(0, len(rows), 256):
        chunk = rows[start : start + 256]
        inputs, x0 = batches.batch(chunk, np.zeros(len(chunk), dtype=np.int64))
        total += float(((head(fusion(**inputs)) - x0) ** 2).mean()) * len(chunk)
    fusion.train()
    return total / max(1, len(rows))


def pretrain_fusion(cfg: FusionPretrainConfig) -> dict:
    torch.manual_seed(cfg.seed)
    torch.set_num_threads(cfg.threads)
    if not cfg.init_from:
        raise ValueError("init_from: the step-1 checkpoint the fusion is made for")
    step1 = torch.load(cfg.init_from, map_location="cpu", weights_only=False)
    model_cfg = fusion_model_config(cfg, step1)
    latent_scale = float(step1["latent_scale"])
    del step1
    out_dir = Path(cfg.out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = prepare_diffusion_data(cfg.dataset_dir, cfg.model_dir, cfg.limit_samples, with_text=False)
    if data.latents.shape[-1] != model_cfg.slot_values:
        raise ValueError(f"{cfg.init_from} takes slot tokens of {model_cfg.slot_values} values, the data's have {data.latents.shape[-1]}")
    train_rows = np.nonzero(~data.validation)[0]
    val_rows = np.nonzero(data.validation)[0]
    if len(val_rows) == 0:  # tiny sets (tests): validate on the training rows
        val_rows = train_rows[: max(1, len(train_rows) // 4)]

    fusion = PatternDiT(model_cfg).fusion  # initialised as a step-2 model's new fusion
    head = torch.nn.Linear(model_cfg.width, model_cfg.slot_values)  # the head of step 2's `sketch_latent_weight`
    trained = list(fusion.parameters()) + list(head.parameters())
    optimizer = torch.optim.AdamW(trained, lr=cfg.learning_rate, weight_decay=cfg.weight_decay)
    batches = LatentBatches(data, latent_scale)
    slot_mean = torch.from_numpy(data.latents[train_rows].mean(axis=0) / latent_scale)  # (39, S)
    baseline = float(((torch.from_numpy(data.latents[val_rows] / latent_scale) - slot_mean) ** 2).mean())

    step, elapsed_before = 0, 0.0
    history = {"step": [], "train_loss": [], "val_loss": [], "slot_mean_mse": baseline}
    ckpt_path = out_dir / "ckpt.pt"
    if ckpt_path.exists():
        ckpt = torch.load(ckpt_path, map_location="cpu", weights_only=False)
        fusion.load_state_dict({k.removeprefix("fusion."): v for k, v in ckpt["model"].items()})
        head.load_state_dict(ckpt["sketch_latent_head"])
        optimizer.load_state_dict(ckpt["optimizer"])
        step, history, elapsed_before = ckpt["step"], ckpt["history"], ckpt.get("elapsed_s", 0.0)
        print(f"resumed from {ckpt_path} at step {step}")
    start = time.time()

    def save() -> None:
        torch.save(
            {
                "model": {f"fusion.{k}": v for k, v in fusion.state_dict().items()},  # the step-2 model's names
                "sketch_latent_head": head.state_dict(),
                "optimizer": optimizer.state_dict(),
                "step": step,
                "config": asdict(cfg),
                "model_config": model_cfg.to_dict(),
                "history": history,
                "latent_scale": latent_scale,
                "latent_space": data.latent_space,
                "elapsed_s": elapsed_before + time.time() - start,
            },
            ckpt_path,
        )

    rng = np.random.default_rng(cfg.seed + step)
    minutes = lambda: (elapsed_before + time.time() - start) / 60  # noqa: E731
    stop, running = [], []
    previous_handler = signal.signal(signal.SIGTERM, lambda *_: stop.append(True))
    bar = tqdm(total=cfg.max_steps, initial=step, desc="fusion pretraining", unit="it")
    fusion.train()
    while step < cfg.max_steps and minutes() < cfg.max_minutes and not stop:
        for group in optimizer.param_groups:
            group["lr"] = learning_rate(step, cfg, minutes())
        rows = rng.choice(train_rows, cfg.batch_size, replace=len(train_rows) < cfg.batch_size)
        inputs, x0 = batches.batch(rows, rng.integers(0, data.sketches.shape[2], len(rows)))
        loss = ((head(fusion(**inputs)) - x0) ** 2).mean()
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(trained, 1.0)
        optimizer.step()
        running.append(loss.item())
        step += 1
        bar.update(1)
        if step % cfg.eval_interval == 0 or step == cfg.max_steps:
            history["step"].append(step)
            history["train_loss"].append(float(np.mean(running)))
            history["val_loss"].append(validation_mse(fusion, head, batches, val_rows))
            running = []
            bar.set_postfix(train=f"{history['train_loss'][-1]:.4f}", val=f"{history['val_loss'][-1]:.4f}")
            save()
    bar.close()
    signal.signal(signal.SIGTERM, previous_handler)
    if not history["step"] or history["step"][-1] != step:
        history["step"].append(step)
        history["train_loss"].append(float(np.mean(running)) if running else float("nan"))
        history["val_loss"].append(validation_mse(fusion, head, batches, val_rows))
    save()
    if stop:
        print(f"fusion pretraining: stopped by SIGTERM at step {step}; checkpoint {ckpt_path} (rerun to resume)")
        return {"step": step, "history": history, "checkpoint": str(ckpt_path), "stopped": True}
    if cfg.plot_path:
        plot_history(history, cfg.plot_path, "sketch-body fusion pretraining", quantity="x_0 MSE")
    print(
        f"fusion pretraining: {step} steps in {minutes():.1f} min, train x_0 MSE {history['train_loss'][-1]:.4f}, "
        f"val x_0 MSE {history['val_loss'][-1]:.4f} (per-slot mean {baseline:.4f}), {len(train_rows)} train / {len(val_rows)} val"
    )
    return {"step": step, "history": history, "checkpoint": str(ckpt_path)}
