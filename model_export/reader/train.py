"""Training of the sketch reader: `sewingldm train reader --config model_export/configs/reader.yaml`.

Batches are drawn with weights that even out the garment groups (kind x hood x sleeves: hoods are 4% of the
data), augmented on the fly (mirror, stroke thickness, a small shift and scale), and scored by cross-entropy
on every head that applies. Validation reports each head's accuracy and the four properties of the
recognition check (kind, sleeves or not, hood or not, skirt or pants) read jointly as the service reads them.
Checkpoints are resumable; the run stops at `max_steps` or `max_minutes`.

With `labels: slots` the same network is trained as the slot reader: one logit per panel slot, binary cross-entropy
on which slots the drawn pattern fills (a mirrored drawing shows the mirrored slots), validated by how often the
whole set, and the slots it is sure are empty (`EMPTY_SLOT_BELOW`), are right. A two-view reader (`model_overrides:
{views: 2}`, on reader sets built with `--back`) reads front and back as two channels; its back is left blank in a
share `back_dropout` of the training drawings, so that a front drawing alone still reads (the API's back is optional).
"""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F
from tqdm import tqdm

from model_export.data import config_from_file
from model_export.reader.data import load_reader_set
from model_export.reader.model import ReaderConfig, SketchReader
from service.conditions.attributes import GarmentAttributes, recognition_properties
from service.inference.sketch_reader import (
    EMPTY_SLOT_BELOW, HEAD_SIZES, IGNORE, NUM_LOGITS, READER_HEADS, filled_probabilities, reading_from_logits,
)
from service.pattern.panel_slots import MIRRORED_SLOTS, NUM_SLOTS

HEAD_INDEX = {head: h for h, head in enumerate(READER_HEADS)}


@dataclass
class TrainConfig:
    data_dirs: tuple[str, ...] = ("runs/reader_base",)
    out_dir: str = "runs/reader"
    batch_size: int = 64
    learning_rate: float = 2e-3
    min_learning_rate: float = 5e-5
    weight_decay: float = 0.05
    max_steps: int = 3000
    max_minutes: float = 20.0
    eval_interval: int = 500
    kind_weight: float = 2.0
    threads: int = 2
    seed: int = 0
    labels: str = "attributes"  # or "slots": the slot reader
    back_dropout: float = 0.3  # two-view readers: the share of training drawings shown without their back
    balance_bottom_types: bool = False  # batches weighted by the bottom's type too (`group_weights`)
    init_from: str = ""  # a checkpoint whose weights start a new run (fine-tuning; the optimizer and step start anew)
    model_overrides: dict | None = None

    @classmethod
    def from_file(cls, path: str | Path) -> "TrainConfig":
        return config_from_file(cls, path)


def label_properties(labels: np.ndarray) -> tuple:
    """The recognition check's four properties (`attributes.recognition_properties`) of one label row."""
    value = {head: (READER_HEADS[head][labels[h]] if labels[h] != IGNORE else None) for head, h in HEAD_INDEX.items()}
    collar = value["collar"]
    attributes = GarmentAttributes(kind=value["kind"], top=value["top"], bottom=value["bottom"], sleeve_length=value["sleeve_length"],
                                   collar=collar, hood=None if collar is None else collar == "hood")
    return tuple(recognition_properties(attributes).values())


def reading_properties(logits: np.ndarray) -> tuple:
    """The same four properties of the reading the service makes of these logits."""
    return tuple(recognition_properties(reading_from_logits(logits).attributes).values())


def group_weights(labels: np.ndarray, by_bottom_type: bool = False) -> np.ndarray:
    """Sampling weights (N,) that give each coarse group (kind, sleeves, hood, bottom) the square root of its share;
    with `by_bottom_type` the groups are split by the bottom's type too (tiered, paneled, godet skirts: rare, and
    the panel counts the slot reader gets wrong)."""
    groups = [label_properties(row) + ((int(row[HEAD_INDEX["bottom"]]),) if by_bottom_type else ()) for row in labels]
    counts = Counter(groups)
    weights = np.array([1.0 / np.sqrt(counts[g]) for g in groups])
    return weights / weights.sum()


def augment(batch: torch.Tensor, generator: torch.Generator) -> tuple[torch.Tensor, torch.Tensor]:
    """(B, V, H, W) -> (the same drawings mirrored half the time (every view at once: the garment is mirrored),
    thickened or thinned, shifted and scaled a little; which were mirrored (B,) bool)."""
    b = batch.shape[0]
    flip = torch.rand(b, generator=generator) < 0.5
    batch = torch.where(flip[:, None, None, None], batch.flip(-1), batch)
    thick = torch.rand(b, generator=generator)
    dilated = F.max_pool2d(batch, 3, 1, 1)
    batch = torch.where((thick < 0.25)[:, None, None, None], dilated, batch)
    scale = 1.0 + (torch.rand(b, generator=generator) - 0.5) * 0.16  # (B,)
    shift = (torch.rand(b, 2, generator=generator) - 0.5) * 0.1  # (B, 2)
    theta = torch.zeros(b, 2, 3)
    theta[:, 0, 0] = theta[:, 1, 1] = scale
    theta[:, :, 2] = shift
    grid = F.affine_grid(theta, list(batch.shape), align_corners=False)
    return F.grid_sample(batch, grid, align_corners=False, padding_mode="zeros"), flip


def reader_loss(logits: torch.Tensor, labels: torch.Tensor, kind_weight: float) -> torch.Tensor:
    """Sum over heads of the cross-entropy where the head applies (logits (B, NUM_LOGITS), labels (B, heads))."""
    total, start = logits.new_zeros(()), 0
    for h, size in enumerate(HEAD_SIZES):
        target = labels[:, h]
        if (target != IGNORE).any():
            weight = kind_weight if h == HEAD_INDEX["kind"] else 1.0
            total = total + weight * F.cross_entropy(logits[:, start:start + size], target, ignore_index=IGNORE)
        start += size
    return total


def slot_loss(logits: torch.Tensor, slots: torch.Tensor) -> torch.Tensor:
    """Binary cross-entropy of each slot's logit (B, 39) against whether the pattern fills it (B, 39), summed over
    the slots (a missed gore weighs as much in a skirt of 15 slots as a missed hood in a top)."""
    return F.binary_cross_entropy_with_logits(logits, slots.float(), reduction="none").sum(-1).mean()


def whole_set_right(logits: np.ndarray, slots: np.ndarray) -> np.ndarray:
    """(N,) bool: the drawings whose every slot is read right at p = 0.5 ((N, 39) logits against (N, 39) filled slots)."""
    return ((logits > 0.0) == slots).all(1)


def slot_metrics(logits: np.ndarray, slots: np.ndarray) -> dict:
    """The slot reader's figures on (N, 39) logits against (N, 39) filled slots: per-slot accuracy, the whole set and
    the panel count right (at p = 0.5), and for the sampler's use (`EMPTY_SLOT_BELOW`): the share of the slots it is
    sure are empty that are, and of drawings where no filled slot is called empty so."""
    filled = logits > 0.0
    sure_empty = filled_probabilities(logits) < EMPTY_SLOT_BELOW
    return {"slot_accuracy": float((filled == slots).mean()), "set_exact": float(whole_set_right(logits, slots).mean()),
            "count_right": float((filled.sum(1) == slots.sum(1)).mean()),
            "sure_empty_share": float(sure_empty[~slots].mean()),
            "sure_empty_precision": float((~slots[sure_empty]).mean()) if sure_empty.any() else 1.0,
            "sure_empty_all_right": float((~(sure_empty & slots)).all(1).mean())}


@torch.no_grad()
def model_logits(model: SketchReader, sketches: np.ndarray, batch: int = 256) -> np.ndarray:
    """(N, V, 128, 128) uint8 drawings (V views) -> (N, outputs) logits, in eval mode."""
    model.eval()
    logits = np.concatenate([model(torch.from_numpy(sketches[i:i + batch]).float() / 255.0).numpy()
                             for i in range(0, len(sketches), batch)])
    model.train()
    return logits


def evaluate_reader(model: SketchReader, sketches: np.ndarray, labels: np.ndarray, batch: int = 256) -> dict:
    """Accuracy per head (where it applies) and of the four coarse properties, on (N, 1, 128, 128) uint8 drawings."""
    logits = model_logits(model, sketches, batch)
    metrics, start = {}, 0
    for h, (head, size) in enumerate(zip(READER_HEADS, HEAD_SIZES)):
        applies = labels[:, h] != IGNORE
        predicted = logits[:, start:start + size].argmax(1)
        metrics[head] = float((predicted[applies] == labels[applies, h]).mean()) if applies.any() else float("nan")
        start += size
    coarse = np.array([[a == b for a, b in zip(reading_properties(z), label_properties(y))] for z, y in zip(logits, labels)])
    for k, name in enumerate(("coarse_kind", "coarse_sleeves", "coarse_hood", "coarse_bottom")):
        metrics[name] = float(coarse[:, k].mean())
    metrics["coarse_all_four"] = float(coarse.all(axis=1).mean())
    return metrics


def reader_arrays(data_dirs: tuple[str, ...], views: int, with_slots: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Reader sets joined: (sketches (N, K, V, 128, 128): each drawing's front, and back where V = 2; attribute labels
    (N, heads), filled slots (N, 39; all False unless `with_slots`), validation (N,))."""
    parts = [load_reader_set(d) for d in data_dirs]
    if views == 2 and any("back_sketches" not in p for p in parts):
        raise ValueError("a two-view reader needs reader sets built with their backs (`sewingldm dataset reader --back`)")
    variants = min(p["sketches"].shape[1] for p in parts)
    keys = ("sketches", "back_sketches")[:views]
    sketches = np.concatenate([np.stack([p[key][:, :variants] for key in keys], axis=2) for p in parts])  # (N, K, V, 128, 128)
    if with_slots and any("slots" not in p for p in parts):
        raise ValueError("labels: slots needs reader sets built with their slots (`sewingldm dataset reader` again)")
    slots = np.concatenate([p["slots"] for p in parts]) if with_slots else np.zeros((len(sketches), NUM_SLOTS), bool)
    return sketches, np.concatenate([p["labels"] for p in parts]), slots, np.concatenate([p["validation"] for p in parts])


def every_variant(rows: np.ndarray, sketches: np.ndarray, *per_sample: np.ndarray) -> tuple[np.ndarray, ...]:
    """The drawings of samples `rows` one variant a row, (M K, V, 128, 128) from (N, K, V, 128, 128), and each
    per-sample array (N, ...) repeated to match, (M K, ...)."""
    variants = sketches.shape[1]
    return (sketches[rows].reshape(-1, *sketches.shape[2:]), *(np.repeat(a[rows], variants, axis=0) for a in per_sample))


def front_only(drawings: np.ndarray) -> np.ndarray:
    """Two-view drawings (N, 2, 128, 128) with the back left blank, as a request that sends a front drawing alone."""
    blank = drawings.copy()
    blank[:, 1] = 0
    return blank


def train(cfg: TrainConfig) -> dict:
    torch.manual_seed(cfg.seed)
    torch.set_num_threads(cfg.threads)
    out = Path(cfg.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if cfg.labels not in ("attributes", "slots"):
        raise ValueError(f"labels: attributes or slots, not {cfg.labels!r}")
    reads_slots = cfg.labels == "slots"
    model_cfg = ReaderConfig(**{"outputs": NUM_SLOTS if reads_slots else NUM_LOGITS, **(cfg.model_overrides or {})})
    if model_cfg.views not in (1, 2) or (model_cfg.views == 2 and not reads_slots):
        raise ValueError(f"views: 1, or 2 for a slot reader, not {model_cfg.views}")
    sketches, labels, slots, validation = reader_arrays(cfg.data_dirs, model_cfg.views, reads_slots)
    train_idx, val_idx = np.nonzero(~validation)[0], np.nonzero(validation)[0]
    weights = group_weights(labels[train_idx], cfg.balance_bottom_types)
    model = SketchReader(model_cfg)
    optimizer = torch.optim.AdamW(model.parameters(), lr=cfg.learning_rate, weight_decay=cfg.weight_decay)
    ckpt_path = out / "ckpt.pt"
    step, elapsed, history = 0, 0.0, []
    if ckpt_path.exists():
        ckpt = torch.load(ckpt_path, map_location="cpu", weights_only=False)
        model.load_state_dict(ckpt["model"])
        optimizer.load_state_dict(ckpt["optimizer"])
        step, elapsed, history = ckpt["step"], ckpt["elapsed"], ckpt["history"]
    elif cfg.init_from:
        model.load_state_dict(torch.load(cfg.init_from, map_location="cpu", weights_only=False)["model"])
    rng = np.random.default_rng(cfg.seed + step)
    generator = torch.Generator().manual_seed(cfg.seed + step)
    val_sketches, val_labels, val_slots = every_variant(val_idx, sketches, labels, slots)  # every variant of the validation samples
    mirrored = torch.from_numpy(MIRRORED_SLOTS)

    def save() -> None:
        torch.save({"model": model.state_dict(), "optimizer": optimizer.state_dict(), "step": step, "elapsed": elapsed,
                    "history": history, "model_config": asdict(model_cfg), "train_config": asdict(cfg)}, ckpt_path)

    started = time.perf_counter() - elapsed * 60.0
    bar = tqdm(total=cfg.max_steps, initial=step, desc="train reader", unit="step")
    loss_sum, loss_n = 0.0, 0
    while step < cfg.max_steps and (time.perf_counter() - started) / 60.0 < cfg.max_minutes:
        lr = cfg.min_learning_rate + 0.5 * (cfg.learning_rate - cfg.min_learning_rate) * (1 + np.cos(np.pi * step / cfg.max_steps))
        for group in optimizer.param_groups:
            group["lr"] = lr
        rows = train_idx[rng.choice(len(train_idx), cfg.batch_size, p=weights)]
        variant = rng.integers(sketches.shape[1], size=cfg.batch_size)
        batch = torch.from_numpy(sketches[rows, variant]).float() / 255.0  # (B, V, 128, 128)
        if model_cfg.views == 2:  # some drawings come without their back
            no_back = torch.rand(cfg.batch_size, generator=generator) < cfg.back_dropout  # (B,)
            batch[:, 1] = torch.where(no_back[:, None, None], 0.0, batch[:, 1])
        drawings, flipped = augment(batch, generator)
        if reads_slots:
            filled = torch.from_numpy(slots[rows])  # (B, 39)
            filled = torch.where(flipped[:, None], filled[:, mirrored], filled)  # a mirrored drawing shows the mirrored slots
            loss = slot_loss(model(drawings), filled)
        else:
            loss = reader_loss(model(drawings), torch.from_numpy(labels[rows]), cfg.kind_weight)
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        optimizer.step()
        step += 1
        loss_sum, loss_n = loss_sum + loss.item(), loss_n + 1
        bar.update(1)
        if step % cfg.eval_interval == 0 or step == cfg.max_steps:
            elapsed = (time.perf_counter() - started) / 60.0
            if reads_slots:
                val_logits = model_logits(model, val_sketches)
                metrics = slot_metrics(val_logits, val_slots)
                right = whole_set_right(val_logits, val_slots).reshape(len(val_idx), -1)  # (M, K): by drawing of a sample
                metrics["set_exact_by_drawing"] = [round(float(v), 4) for v in right.mean(0)]
                shown = {"val_set": f"{metrics['set_exact']:.3f}"}
                if model_cfg.views == 2:  # the same drawings without their backs
                    metrics["front_only_set_exact"] = slot_metrics(model_logits(model, front_only(val_sketches)), val_slots)["set_exact"]
            else:
                metrics = evaluate_reader(model, val_sketches, val_labels)
                shown = {"val4": f"{metrics['coarse_all_four']:.3f}"}
            history.append({"step": step, "minutes": round(elapsed, 2), "train_loss": loss_sum / loss_n, **metrics})
            bar.set_postfix(loss=f"{loss_sum / loss_n:.3f}", **shown)
            loss_sum, loss_n = 0.0, 0
            save()
    bar.close()
    elapsed = (time.perf_counter() - started) / 60.0
    save()
    last = history[-1] if history else {}
    print(f"train reader: step {step}, {elapsed:.1f} min; validation ({len(val_sketches)} drawings): "
          + ", ".join(f"{k} {v:.3f}" if isinstance(v, float) else f"{k} {v}" for k, v in last.items() if k not in ("step", "minutes")))
    return {"step": step, "minutes": elapsed, "metrics": last, "stopped": step < cfg.max_steps}
