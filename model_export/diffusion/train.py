"""Training of the latent diffusion model, in the paper's two steps (nanoGPT-style plain loop).

    sewingldm train diffusion --config model_export/configs/diffusion_text.yaml   # step 1: text
    sewingldm train diffusion --config model_export/configs/diffusion_cond.yaml   # step 2: + sketch, body

Step 1 trains the whole DiT on text with the caption dropped (-> the empty prompt) 10% of the time.
Step 2 starts from the step-1 checkpoint, adds the sketch-body fusion and trains only it and the output
layers of self- and cross-attention in every block; text and sketch are each dropped with probability 0.25.
Started from a step-2 checkpoint instead, it continues that step 2 (fresh optimizer and schedule); step 1 with
`init_from` continues an earlier model's step 1 (a step-2 model without its fusion), and step 2 with `fusion_from`
starts its fusion from an earlier step 2's.
`out_dir/ckpt.pt` holds model, optimizer, step, config, history and the latent scale; a rerun resumes.
"""

from __future__ import annotations

import math
import signal
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from model_export.data import config_from_file
from model_export.diffusion.data import DiffusionData, prepare_diffusion_data
from model_export.diffusion.model import CONFIGS, FUSION_SHAPE, DiTConfig, PatternDiT
from service.inference.scheduler import TRAIN_TIMESTEPS, cosine_alphas_cumprod


FUSION_OPTIONS = FUSION_SHAPE + ("residual_projection",)  # what step 2 may set in `model_overrides`


@dataclass
class TrainConfig:
    dataset_dir: str = "runs/dataset"
    model_dir: str = "service/models"
    out_dir: str = "runs/dit_text"
    step: int = 1
    init_from: str = ""  # step 2: the step-1 checkpoint; step 1: an earlier model to continue (fresh optimizer and schedule)
    fusion_from: str = ""  # step 2: start the sketch-body fusion from this step-2 checkpoint's instead of a new one
    model: str = "DiT-S"
    model_overrides: dict = field(default_factory=dict)
    batch_size: int = 128
    learning_rate: float = 3e-4
    min_learning_rate: float = 1e-5
    weight_decay: float = 0.0
    warmup_steps: int = 200
    max_steps: int = 20000
    max_minutes: float = 120.0
    eval_interval: int = 250
    text_drop: float = 0.1
    sketch_drop: float = 0.25
    threads: int = 2
    seed: int = 0
    limit_samples: int = 0
    plot_path: str = ""
    # Step 2: weight of an auxiliary loss that makes the fusion's F_bs say what the sketch shows. A linear head
    # (training only, never exported) predicts each slot's clean latent x_0 from F_bs, on the samples whose sketch
    # is given. Through the diffusion loss alone, the fusion of generators 1.3.0-1.5.0 became the same for every
    # sketch (docs/results.md, session 19). 0: no such loss.
    sketch_latent_weight: float = 0.0

    @classmethod
    def from_file(cls, path: str | Path) -> "TrainConfig":
        return config_from_file(cls, path)

    def model_config(self) -> DiTConfig:
        cfg = CONFIGS[self.model]()
        for key, value in self.model_overrides.items():
            setattr(cfg, key, value)
        return cfg


def sketch_and_body(data: DiffusionData, rows: np.ndarray, variant: np.ndarray) -> dict[str, torch.Tensor]:
    """The fusion's inputs of `rows`: each row's sketch `variant` (B, 2, S, S) in [0, 1] and its body (B, 26)."""
    sketch = data.sketches[rows, :, variant].astype(np.float32) / 255.0  # (B, 2, S, S)
    return {"sketch": torch.from_numpy(sketch), "body": torch.from_numpy(data.body[rows].astype(np.float32))}


class Batches:
    """Random training batches: a caption per sample, dropped conditions, noised latents at random t."""

    def __init__(self, data: DiffusionData, rows: np.ndarray, cfg: TrainConfig, latent_scale: float, seed: int):
        self.data, self.rows, self.cfg, self.scale = data, rows, cfg, latent_scale
        self.rng = np.random.default_rng(seed)
        self.abar = torch.from_numpy(cosine_alphas_cumprod()).float()

    def conditions(self, rows: np.ndarray, rng: np.random.Generator, drop: bool = True) -> dict[str, torch.Tensor]:
        d, b = self.data, len(rows)
        caption = rng.integers(0, d.text.shape[1], b)
        text = d.text[rows, caption].astype(np.float32)  # (B, L, 384)
        mask = d.text_mask[rows, caption].copy()  # (B, L)
        text_p = self.cfg.text_drop if self.cfg.step == 1 else self.cfg.sketch_drop
        if drop:
            dropped = rng.random(b) < text_p
            text[dropped] = d.null_text.astype(np.float32)
            mask[dropped] = d.null_mask
        length = max(1, int(mask.any(axis=0).nonzero()[0].max()) + 1)  # drop the padding no caption in the batch uses
        out = {"text": torch.from_numpy(text[:, :length]), "text_mask": torch.from_numpy(mask[:, :length])}
        if self.cfg.step == 2:
            out.update(sketch_and_body(d, rows, rng.integers(0, d.sketches.shape[2], b)))  # the variant drawn first, as ever
            present = np.ones(b, dtype=np.float32)
            if drop:
                present[rng.random(b) < self.cfg.sketch_drop] = 0.0
            out["sketch_present"] = torch.from_numpy(present)
        return out

    def noised(self, rows: np.ndarray, rng: np.random.Generator, t: np.ndarray | None = None):
        x0 = torch.from_numpy(self.data.latents[rows] / self.scale)  # (B, 39, S)
        t = rng.integers(0, TRAIN_TIMESTEPS, len(rows)) if t is None else t
        noise = torch.from_numpy(rng.standard_normal(x0.shape).astype(np.float32))
        abar = self.abar[torch.from_numpy(t)][:, None, None]  # (B, 1, 1)
        x_t = abar.sqrt() * x0 + (1 - abar).sqrt() * noise
        v = abar.sqrt() * noise - (1 - abar).sqrt() * x0
        return x_t, torch.from_numpy(t), v

    def next(self):
        rows = self.rng.choice(self.rows, self.cfg.batch_size, replace=len(self.rows) < self.cfg.batch_size)
        x_t, t, v = self.noised(rows, self.rng)
        return x_t, t, v, self.conditions(rows, self.rng)


def sketch_latent_loss(predicted: torch.Tensor, x_t: torch.Tensor, t: torch.Tensor, v: torch.Tensor, present: torch.Tensor,
                       abar: torch.Tensor) -> torch.Tensor:
    """MSE of the clean latent predicted from F_bs (B, 39, S), over the samples whose sketch is given (present 1).
    x_0 comes back from the noised pair: x_t = a x_0 + s e and v = a e - s x_0 give x_0 = a x_t - s v."""
    a = abar[t].sqrt()[:, None, None]  # (B, 1, 1)
    s = (1 - abar[t]).sqrt()[:, None, None]
    x0 = a * x_t - s * v  # (B, 39, S)
    per_sample = ((predicted - x0) ** 2).mean(dim=(1, 2))  # (B,)
    return (per_sample * present).sum() / present.sum().clamp(min=1.0)


def learning_rate(step: int, cfg: TrainConfig, minutes: float = 0.0) -> float:
    """Linear warmup, then cosine decay over whichever budget runs out first: steps or minutes."""
    if step < cfg.warmup_steps:
        return cfg.learning_rate * (step + 1) / cfg.warmup_steps
    progress = min(1.0, max((step - cfg.warmup_steps) / max(1, cfg.max_steps - cfg.warmup_steps), minutes / cfg.max_minutes))
    return cfg.min_learning_rate + 0.5 * (cfg.learning_rate - cfg.min_learning_rate) * (1 + math.cos(math.pi * progress))


@torch.no_grad()
def validation_loss(model: PatternDiT, batches: Batches, rows: np.ndarray, seed: int = 1234, with_sketch: bool = True) -> float:
    """v-MSE on the validation rows at fixed noise, timesteps and captions (comparable between evaluations).
    with_sketch=False (step 2): the same, every sketch left out; the difference is what the sketch gives."""
    model.eval()
    rng = np.random.default_rng(seed)
    losses = []
    for start in range(0, len(rows), 256):
        chunk = rows[start : start + 256]
        t = np.linspace(0, TRAIN_TIMESTEPS - 1, len(chunk)).astype(np.int64)
        x_t, t, v = batches.noised(chunk, rng, t)
        conditions = batches.conditions(chunk, rng, drop=False)
        if not with_sketch:
            conditions["sketch_present"] = torch.zeros_like(conditions["sketch_present"])
        pred = model(x_t, t, **conditions)
        losses.append(float(((pred - v) ** 2).mean()) * len(chunk))
    model.train()
    return sum(losses) / max(1, len(rows))


def build_model(cfg: TrainConfig, slot_values: int) -> tuple[PatternDiT, float | None, dict | None]:
    """The model of this step, and, when it starts from `init_from`, that checkpoint's latent scale and the
    checkpoint itself (None, None for a new step 1). A fusion taken by `fusion_from` brings its sketch-latent head: it
    is in the returned checkpoint's "sketch_latent_head". `slot_values` is the width of the data's slot tokens (the
    auto-encoder's groups x latent_dim), which the model must match."""
    if cfg.step == 1 and not cfg.init_from:
        model_cfg = cfg.model_config()
        model_cfg.slot_values = slot_values
        return PatternDiT(model_cfg), None, None
    if not cfg.init_from:
        raise ValueError("step 2 needs init_from: the step-1 checkpoint")
    ckpt = torch.load(cfg.init_from, map_location="cpu", weights_only=False)
    weights = ckpt["model"]
    if cfg.step == 1:  # step 1 continued from an earlier model; a step-2 model's fusion is left out of it
        weights = {k: v for k, v in weights.items() if not k.startswith("fusion.")}
        model = PatternDiT(DiTConfig(**{**ckpt["model_config"], "with_conditions": False}))
    else:
        model = PatternDiT(DiTConfig(**ckpt["model_config"]))
    model.load_state_dict(weights)
    if model.cfg.slot_values != slot_values:
        raise ValueError(f"the checkpoint {cfg.init_from} takes slot tokens of {model.cfg.slot_values} values, "
                         f"the auto-encoder in {cfg.model_dir} makes {slot_values}: train step 1 on this auto-encoder first")
    if cfg.step == 2 and not model.cfg.with_conditions:
        # A step-1 checkpoint: the fusion is new (shaped by the fusion options of `model_overrides`), or the one of
        # `fusion_from`.
        other = sorted(set(cfg.model_overrides) - set(FUSION_OPTIONS))
        if other:
            raise ValueError(f"model_overrides {other}: step 2 keeps its step-1 model; only {list(FUSION_OPTIONS)} shape the new fusion")
        for key, value in cfg.model_overrides.items():
            setattr(model.cfg, key, value)
        model.add_conditions()
        if cfg.fusion_from:
            donor_ckpt = torch.load(cfg.fusion_from, map_location="cpu", weights_only=False)
            fusion = {k.removeprefix("fusion."): v for k, v in donor_ckpt["model"].items() if k.startswith("fusion.")}
            if not fusion:
                raise ValueError(f"fusion_from: {cfg.fusion_from} holds no sketch-body fusion (a step-1 checkpoint?)")
            defaults = DiTConfig()  # a donor made before a shape option existed has its default
            shaped = {key: donor_ckpt["model_config"].get(key, getattr(defaults, key)) for key in FUSION_SHAPE + ("width", "heads")}
            differ = {key: (value, getattr(model.cfg, key)) for key, value in shaped.items() if value != getattr(model.cfg, key)}
            if differ:
                raise ValueError(f"fusion_from: {cfg.fusion_from}'s fusion is shaped otherwise (its value, this model's): {differ}; "
                                 "set the same fusion options in model_overrides")
            missing, unexpected = model.fusion.load_state_dict(fusion, strict=False)
            # A fusion made without the residual projection gives the rest; the projection stays zero.
            if unexpected or any(not key.startswith("residual.") for key in missing):
                raise ValueError(f"fusion_from: {cfg.fusion_from}'s fusion does not fit this model: missing {missing}, unexpected {unexpected}")
            if "sketch_latent_head" in donor_ckpt:  # a pretrained fusion (or an earlier step 2): its head with it
                ckpt = {**ckpt, "sketch_latent_head": donor_ckpt["sketch_latent_head"]}
    # A step-2 checkpoint in step 2 (an earlier step 2, or one rebuilt from an export by `recover.py`): that step 2
    # continues, with a fresh optimizer and schedule.
    return model, float(ckpt["latent_scale"]), ckpt


def train(cfg: TrainConfig) -> dict:
    torch.manual_seed(cfg.seed)
    torch.set_num_threads(cfg.threads)
    out_dir = Path(cfg.out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    data = prepare_diffusion_data(cfg.dataset_dir, cfg.model_dir, cfg.limit_samples)
    train_rows = np.nonzero(~data.validation)[0]
    val_rows = np.nonzero(data.validation)[0]
    if len(val_rows) == 0:  # tiny sets (tests): validate on the training rows
        val_rows = train_rows[: max(1, len(train_rows) // 4)]

    model, init_scale, init_ckpt = build_model(cfg, data.latents.shape[-1])
    latent_scale = init_scale or float(data.latents[train_rows].std())
    params = model.parameters() if cfg.step == 1 else model.step2_parameters()
    if cfg.step == 2:
        for p in model.parameters():
            p.requires_grad_(False)
        for p in model.step2_parameters():
            p.requires_grad_(True)
    # The auxiliary head of `sketch_latent_weight`: F_bs (B, 39, D) -> x_0 (B, 39, S); it lives in the checkpoint only.
    latent_head = torch.nn.Linear(model.cfg.width, model.cfg.slot_values) if cfg.step == 2 and cfg.sketch_latent_weight > 0 else None
    if latent_head is not None and init_ckpt is not None and "sketch_latent_head" in init_ckpt:
        latent_head.load_state_dict(init_ckpt["sketch_latent_head"])  # a step 2 continued, or the fusion_from donor's head
    trained = [p for p in params if p.requires_grad] + (list(latent_head.parameters()) if latent_head is not None else [])
    optimizer = torch.optim.AdamW(trained, lr=cfg.learning_rate, weight_decay=cfg.weight_decay)
    step, history, elapsed_before = 0, {"step": [], "train_loss": [], "val_loss": []}, 0.0
    ckpt_path = out_dir / "ckpt.pt"
    if ckpt_path.exists():
        ckpt = torch.load(ckpt_path, map_location="cpu", weights_only=False)
        model.load_state_dict(ckpt["model"])
        if latent_head is not None and "sketch_latent_head" in ckpt:
            latent_head.load_state_dict(ckpt["sketch_latent_head"])
        optimizer.load_state_dict(ckpt["optimizer"])
        step, history, latent_scale = ckpt["step"], ckpt["history"], ckpt["latent_scale"]
        elapsed_before = ckpt.get("elapsed_s", 0.0)
        print(f"resumed from {ckpt_path} at step {step}")

    def save() -> None:
        torch.save(
            {
                "model": model.state_dict(),
                "optimizer": optimizer.state_dict(),
                "step": step,
                "config": asdict(cfg),
                "model_config": model.cfg.to_dict(),
                "history": history,
                "latent_scale": latent_scale,
                "latent_space": data.latent_space,
                "elapsed_s": elapsed_before + time.time() - start,
                "train_ids": [data.ids[i] for i in train_rows],
                **({"sketch_latent_head": latent_head.state_dict()} if latent_head is not None else {}),
            },
            ckpt_path,
        )

    start, running, running_latent = time.time(), [], []
    batches = Batches(data, train_rows, cfg, latent_scale, cfg.seed + step)
    if step == 0 and init_ckpt is not None:
        # Where a run from an earlier model starts, on this data (for a continued run: the figure the previous run
        # ended with, if the data was rebuilt the same).
        print(f"starting model {cfg.init_from}: validation v-MSE {validation_loss(model, batches, val_rows):.4f}", flush=True)
    bar = tqdm(total=cfg.max_steps, initial=step, desc=f"diffusion step {cfg.step}", unit="it")
    model.train()
    minutes = lambda: (elapsed_before + time.time() - start) / 60  # noqa: E731  (a resumed run keeps its clock)
    stop = []
    # SIGTERM (kill, a scheduler's preemption) ends the run after the current step, with a checkpoint.
    previous_handler = signal.signal(signal.SIGTERM, lambda *_: stop.append(True))
    while step < cfg.max_steps and minutes() < cfg.max_minutes and not stop:
        for group in optimizer.param_groups:
            group["lr"] = learning_rate(step, cfg, minutes())
        x_t, t, v, conditions = batches.next()
        fused = []
        hook = model.fusion.register_forward_hook(lambda module, inputs, output: fused.append(output)) if latent_head is not None else None
        v_loss = ((model(x_t, t, **conditions) - v) ** 2).mean()
        loss = v_loss
        if hook is not None:
            hook.remove()
            latent_loss = sketch_latent_loss(latent_head(fused[0]), x_t, t, v, conditions["sketch_present"], batches.abar)
            loss = v_loss + cfg.sketch_latent_weight * latent_loss
            running_latent.append(latent_loss.item())
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(trained, 1.0)
        optimizer.step()
        running.append(v_loss.item())  # the v-MSE alone, comparable with validation and with runs without the head
        step += 1
        bar.update(1)
        if step % cfg.eval_interval == 0 or step == cfg.max_steps:
            val = validation_loss(model, batches, val_rows)
            history["step"].append(step)
            history["train_loss"].append(float(np.mean(running)))
            history["val_loss"].append(val)
            if cfg.step == 2:  # whether the fusion is used at all: rounds 1-4 gained 0.0002 from the sketch
                history.setdefault("val_loss_no_sketch", []).append([step, validation_loss(model, batches, val_rows, with_sketch=False)])
            if running_latent:  # the head's x_0 MSE over the samples with a sketch, training batches
                history.setdefault("train_sketch_latent", []).append([step, float(np.mean(running_latent))])
            running, running_latent = [], []
            bar.set_postfix(train=f"{history['train_loss'][-1]:.4f}", val=f"{val:.4f}")
            save()
    bar.close()
    signal.signal(signal.SIGTERM, previous_handler)
    if stop:
        save()
        print(f"diffusion step {cfg.step}: stopped by SIGTERM at step {step}; checkpoint {ckpt_path} (rerun to resume)")
        return {"step": step, "history": history, "checkpoint": str(ckpt_path), "stopped": True}
    if not history["step"] or history["step"][-1] != step:
        history["step"].append(step)
        history["train_loss"].append(float(np.mean(running)) if running else float("nan"))
        history["val_loss"].append(validation_loss(model, batches, val_rows))
    save()
    if cfg.plot_path:
        plot_history(history, cfg.plot_path, f"diffusion step {cfg.step}")
    sketch_gain = ""
    if history.get("val_loss_no_sketch"):
        at, without = history["val_loss_no_sketch"][-1]
        sketch_gain = f" ({without:.4f} without the sketch at step {at})"
    print(
        f"diffusion step {cfg.step}: {step} steps in {minutes():.1f} min, train v-loss {history['train_loss'][-1]:.4f}, "
        f"val v-loss {history['val_loss'][-1]:.4f}{sketch_gain}, latent scale {latent_scale:.4f}, {len(train_rows)} train / {len(val_rows)} val"
    )
    return {"step": step, "history": history, "checkpoint": str(ckpt_path)}


def plot_history(history: dict, path: str | Path, title: str, quantity: str = "v-MSE") -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.plot(history["step"], history["train_loss"], label=f"train {quantity}")
    ax.plot(history["step"], history["val_loss"], label=f"validation {quantity}")
    if history.get("val_loss_no_sketch"):
        at, without = zip(*history["val_loss_no_sketch"])
        ax.plot(at, without, label=f"validation {quantity}, sketches left out")
    if history.get("slot_mean_mse"):  # the fusion's pretraining: what the per-slot mean latent scores
        ax.axhline(history["slot_mean_mse"], color="grey", linestyle="--", label="validation, per-slot mean")
    ax.set_xlabel("step")
    ax.set_ylabel("loss")
    ax.set_yscale("log")
    ax.set_title(title)
    ax.legend()
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
