"""Training of the pattern auto-encoder: a plain loop that reads top to bottom (nanoGPT style).

    sewingldm train ae --config model_export/configs/ae.yaml

The config file names a handful of values (below); `out_dir` gets `ckpt.pt` (model, optimizer, step,
config, history, statistics), which a rerun resumes from. Training stops at `max_steps` or after
`max_minutes`, whichever comes first, and ends with a summary line.

`init_from_models` starts from an installed auto-encoder (its ONNX files and statistics, e.g. service/models)
instead of random weights, and `freeze_encoder` trains the decoder alone: the latent codes stay exactly what
they were, so the generator trained on them stays valid while the decoder learns to read them more precisely.
`freeze_decoder` trains the encoder alone, the other way round: the decoder, and so what every code means, stays, and
the encoder learns to pick the codes that this decoder turns into the pattern most precisely.
"""

from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import torch
from tqdm import tqdm

from model_export.ae.losses import autoencoder_losses
from model_export.ae.model import CONFIGS, AutoEncoderConfig, PatternAutoEncoder, filled_slot_tokens, grow_decoder, grow_latent
from model_export.data import config_from_file, encode_samples, find_samples, ids_hash, is_validation_id, split_samples
from service.pattern import representation as rep
from service.pattern.representation import NUM_SLOTS
from service.pattern.standardization import FeatureStatistics, compute_statistics, standardize


@dataclass
class TrainConfig:
    data_dirs: list[str] = field(default_factory=lambda: ["../shared/data/garmentcodedata"])
    out_dir: str = "runs/ae"
    model: str = "AE-S"
    model_overrides: dict = field(default_factory=dict)
    validation_fraction: float = 0.1
    batch_size: int = 64
    learning_rate: float = 1e-3
    min_learning_rate: float = 2e-5
    weight_decay: float = 0.01
    warmup_steps: int = 200
    max_steps: int = 6000
    max_minutes: float = 110.0
    eval_interval: int = 250
    loss_weights: tuple = (5.0, 1.0, 1.0, 1.0)
    threads: int = 2
    seed: int = 0
    limit_samples: int = 0  # > 0: use only the first N samples (tests)
    plot_path: str = "docs/ae_training.png"
    init_from_models: str = ""  # a model dir: start from its installed auto-encoder (weights and statistics)
    freeze_encoder: bool = False  # train the decoder only: the codes, and the generator's latent space, stay
    freeze_decoder: bool = False  # train the encoder only: what each code decodes to, and so the generator, stays
    # > 0 with `init_from_models`: grow the installed decoder to this many blocks (`grow_decoder`, identity blocks
    # appended) before training it.
    grow_decoder_to: int = 0
    # > 0 with `init_from_models`: grow the installed decoder's output head to this many head blocks (`grow_decoder`).
    grow_head_to: int = 0
    # > 0 with `init_from_models`: grow the installed latent to this many groups a slot (`grow_latent`); the installed
    # groups become the base codes. With `freeze_base_codes` the encoder's trunk and its base-code rows stay as
    # installed, so the base codes are exactly the generator's latent space; the new rows and the decoder train.
    grow_latent_to: int = 0
    freeze_base_codes: bool = False
    # The chance that a training pattern's extra groups are zeroed: the decoder learns to decode base codes alone
    # (what a generator trained on the base latent draws) as well as the whole latent.
    extra_group_dropout: float = 0.0
    # > 0: leave out the patterns with a standardized feature beyond this magnitude (`within_range`). Random engine
    # designs include panels metres wide, whose squared errors would outweigh the rest of a batch.
    max_standardized_value: float = 0.0
    # The chances that a code value of a filled slot is moved 1, 2, 3, 4 levels before decoding (`code_moves`): the
    # misses of the installed generator's first draws against the encoder's codes of 60 training patterns, with a
    # prompt, a sketch and the body, were 15%, 5.3%, 2.6% and 2.1% of the values (docs/results.md, session 33).
    # Empty: the codes are decoded as the encoder gives them.
    code_noise: list[float] = field(default_factory=list)
    # The share of training patterns whose codes are moved; each such pattern's chances are `code_noise` times a
    # scale drawn uniformly from [0, 2], so the decoder sees codes from exact to twice a denoiser's misses.
    code_noise_share: float = 0.0
    # Files of codes a generator drew beside the patterns they were drawn for (`sewingldm dataset drawn`): the
    # decoder also learns to decode those codes into those patterns, `drawn_share` of every batch. Pairs of samples
    # with `is_validation_id(id, DRAWN_HELD_OUT)` (a ninth of the training split) are held out to validate on.
    drawn_codes: list[str] = field(default_factory=list)
    drawn_share: float = 0.5

    @classmethod
    def from_file(cls, path: str | Path) -> "TrainConfig":
        return config_from_file(cls, path)

    def model_config(self) -> AutoEncoderConfig:
        cfg = CONFIGS[self.model]()
        for key, value in self.model_overrides.items():
            setattr(cfg, key, value)
        return cfg


def stitch_pair_rows(edge_features: np.ndarray) -> np.ndarray:
    """(R, 29) raw features -> (P, 2) row indices of the stitched edge pairs."""
    rows = np.nonzero((edge_features[:, rep.EDGE_MASK] > 0) & (edge_features[:, rep.STITCH_MASK] > 0))[0]
    pairs = rep.pair_stitched_edges(edge_features[rows, rep.STITCH_TAG])
    return np.array([(rows[i], rows[j]) for i, j in pairs], dtype=np.int64).reshape(-1, 2)


@dataclass
class PreparedSplit:
    """A split as model inputs: standardized features (N, R, 29) float32 and stitch pairs (N, P, 2), -1 padded."""

    ids: list[str]
    features: torch.Tensor
    pairs: torch.Tensor


def prepare_split(raw: np.ndarray, ids: list[str], stats: FeatureStatistics) -> PreparedSplit:
    pair_lists = [stitch_pair_rows(f.astype(np.float64)) for f in raw]
    max_pairs = max((len(p) for p in pair_lists), default=1)
    pairs = np.full((len(raw), max(max_pairs, 1), 2), -1, dtype=np.int64)
    for k, p in enumerate(pair_lists):
        pairs[k, : len(p)] = p
    features = standardize(raw.astype(np.float64), stats).astype(np.float32)
    return PreparedSplit(ids, torch.from_numpy(features), torch.from_numpy(pairs))


@dataclass
class DrawnSplit(PreparedSplit):
    """Drawn pairs as model inputs: the drawn codes (N, T, d) in [-1, 1] beside their patterns' standardized
    features and stitch pairs."""

    codes: torch.Tensor = None


DRAWN_HELD_OUT = 0.2  # ids below it are held out of the drawn pairs; those below 0.1 are not drawn at all


def load_drawn_pairs(paths: list[str], stats: FeatureStatistics, levels: int) -> tuple[DrawnSplit, DrawnSplit]:
    """(training, held-out) drawn pairs of the `sewingldm dataset drawn` files, standardized with `stats`."""
    files = [np.load(path) for path in paths]
    codes = np.concatenate([f["codes"] for f in files]).astype(np.float32) / levels  # (N, T, d)
    raw = np.concatenate([f["features"] for f in files])  # (N, R, 29)
    ids = [str(i) for f in files for i in f["ids"]]
    held = np.array([is_validation_id(i, DRAWN_HELD_OUT) for i in ids], dtype=bool)

    def split(rows: np.ndarray) -> DrawnSplit:
        prepared = prepare_split(raw[rows], [ids[k] for k in rows], stats)
        return DrawnSplit(prepared.ids, prepared.features, prepared.pairs, torch.from_numpy(codes[rows]))

    return split(np.flatnonzero(~held)), split(np.flatnonzero(held))


def _padded_pairs(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Two batches of stitch pairs (B, P, 2), -1 padded, as one (B + B', max P, 2)."""
    width = max(a.shape[1], b.shape[1])
    pad = lambda t: torch.cat([t, torch.full((len(t), width - t.shape[1], 2), -1, dtype=t.dtype)], 1)  # noqa: E731
    return torch.cat([pad(a), pad(b)])


def within_range(split: PreparedSplit, limit: float) -> tuple[PreparedSplit, list[str]]:
    """The split without its patterns whose standardized features exceed `limit` in magnitude, and the ids left out.
    Inactive columns and padding standardize to 0 and binary flags to +-1, so only real values can exceed it."""
    keep = split.features.abs().amax(dim=(1, 2)) <= limit  # (N,)
    kept_ids, left_out = [], []
    for sample_id, kept in zip(split.ids, keep.tolist()):
        (kept_ids if kept else left_out).append(sample_id)
    return PreparedSplit(kept_ids, split.features[keep], split.pairs[keep]), left_out


def learning_rate(cfg: TrainConfig, step: int) -> float:
    """Linear warmup, then cosine decay to `min_learning_rate` at `max_steps`."""
    if step < cfg.warmup_steps:
        return cfg.learning_rate * (step + 1) / cfg.warmup_steps
    progress = min(1.0, (step - cfg.warmup_steps) / max(1, cfg.max_steps - cfg.warmup_steps))
    return cfg.min_learning_rate + 0.5 * (1 + math.cos(math.pi * progress)) * (cfg.learning_rate - cfg.min_learning_rate)


def loss_scales(stats: FeatureStatistics) -> dict[str, torch.Tensor]:
    """The cm statistics the losses read (`autoencoder_losses`' keywords): the edge vectors' std and mean, the
    translations' std."""
    as_tensor = lambda values: torch.tensor(values, dtype=torch.float32)  # noqa: E731
    return {"vector_std": as_tensor(stats.std[rep.EDGE_VECTOR]), "vector_mean": as_tensor(stats.mean[rep.EDGE_VECTOR]),
            "translation_std": as_tensor(stats.std[rep.TRANSLATION])}


def code_moves(features: torch.Tensor, model_cfg: AutoEncoderConfig, chances: list[float], scales: torch.Tensor,
               generator: torch.Generator) -> torch.Tensor:
    """Signed level moves (B, 39 G, d) for the codes of standardized patterns (B, 1443, 29): in each filled slot a
    value moves k levels (k = 1..len(chances)) with chance chances[k - 1] * scales[b], up or down alike; empty slots
    keep their codes, so the decoder still reads a slot's presence as trained."""
    b, t, d = len(features), NUM_SLOTS * model_cfg.groups, model_cfg.latent_dim
    filled = filled_slot_tokens(features, model_cfg.groups)[..., None]  # (B, 39 G, 1)
    p = torch.tensor(chances, dtype=torch.float32)[None, :] * scales[:, None]  # (B, K)
    p = torch.cat([(1.0 - p.sum(1, keepdim=True)).clamp(min=0.0), p], dim=1)  # (B, K + 1): stay, move 1..K
    distance = torch.multinomial(p, t * d, replacement=True, generator=generator).reshape(b, t, d)  # (B, T, d)
    sign = torch.randint(0, 2, (b, t, d), generator=generator) * 2 - 1  # (B, T, d)
    return (distance * sign * filled).float()


@torch.no_grad()
def evaluate_split(model, split: PreparedSplit, scales: dict, cfg: TrainConfig, base_codes_only: bool = False,
                   moved: bool = False) -> dict[str, float]:
    """Mean losses over a split, plus the mean edge-vector error in cm on real edges. `scales`: the losses' cm
    statistics (`loss_scales`). `base_codes_only`: decode each pattern's base codes alone, its extra groups zeroed.
    `moved`: decode codes moved by `cfg.code_noise` at scale 1 (the same moves at every evaluation)."""
    model.eval()
    totals: dict[str, float] = {}
    vector_err, n_edges = 0.0, 0
    generator = torch.Generator().manual_seed(1234)
    for start in range(0, len(split.ids), cfg.batch_size):
        x = split.features[start : start + cfg.batch_size]
        moves = code_moves(x, model.cfg, cfg.code_noise, torch.ones(len(x)), generator) if moved else None
        if isinstance(split, DrawnSplit):  # the drawn codes, decoded
            pred = model.decoder(split.codes[start : start + cfg.batch_size])
        else:
            pred, _ = model(x, torch.zeros(len(x)) if base_codes_only else None, moves)
        losses = autoencoder_losses(pred, x, split.pairs[start : start + cfg.batch_size], weights=cfg.loss_weights, **scales)
        for key, value in losses.items():
            totals[key] = totals.get(key, 0.0) + float(value) * len(x)
        real = x[..., rep.EDGE_MASK] > 0
        err = ((pred[..., 0:2] - x[..., 0:2]) * scales["vector_std"]).norm(dim=-1)
        vector_err += float(err[real].sum())
        n_edges += int(real.sum())
    model.train()
    out = {key: value / len(split.ids) for key, value in totals.items()}
    out["edge_vector_cm"] = vector_err / max(n_edges, 1)
    return out


def plot_history(history: list[dict], path: str | Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    train = [h for h in history if h["split"] == "train"]
    val = [h for h in history if h["split"] == "val"]
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    # the optional lambda_5 and lambda_6 terms, where the run weighted them
    optional = tuple(key for key in ("vertex", "placement") if history and all(key in h for h in history))
    for key in ("loss", "rec", "panel", "stitch", "bce") + optional:
        axes[0].plot([h["step"] for h in train], [h[key] for h in train], label=f"train {key}")
    axes[0].set_yscale("log"); axes[0].set_xlabel("step"); axes[0].legend(fontsize=7); axes[0].set_title("training losses")
    for key in ("loss", "rec", "bce") + optional:
        axes[1].plot([h["step"] for h in val], [h[key] for h in val], marker="o", label=f"val {key}")
    axes[1].set_yscale("log"); axes[1].set_xlabel("step"); axes[1].legend(fontsize=7); axes[1].set_title("validation losses")
    axes[2].plot([h["step"] for h in val], [h["edge_vector_cm"] for h in val], marker="o", label="whole latent")
    # a grown latent: its base codes alone as well; code_noise: codes missed as a denoiser misses them; drawn_codes:
    # the held-out pairs of its files, codes a generator drew (`dataset drawn`) or the code search found (`dataset searched`)
    extra_curves = {"base_edge_vector_cm": "base codes alone", "moved_edge_vector_cm": "codes moved as code_noise",
                    "drawn_edge_vector_cm": "held-out drawn_codes pairs"}
    shown = [key for key in extra_curves if val and all(key in h for h in val)]
    for key in shown:
        axes[2].plot([h["step"] for h in val], [h[key] for h in val], marker="o", label=extra_curves[key])
    if shown:
        axes[2].legend(fontsize=7)
    axes[2].set_yscale("log"); axes[2].set_xlabel("step"); axes[2].set_title("validation edge-vector error (cm)")
    fig.tight_layout()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)


def train(cfg: TrainConfig) -> dict:
    torch.manual_seed(cfg.seed)
    torch.set_num_threads(cfg.threads)
    out_dir = Path(cfg.out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    ckpt_path = out_dir / "ckpt.pt"

    samples = [s for d in cfg.data_dirs for s in find_samples(d)]
    if cfg.limit_samples:
        samples = samples[: cfg.limit_samples]
    train_samples, val_samples = split_samples(samples, cfg.validation_fraction)
    if not val_samples:  # tiny runs: validate on the training samples rather than on nothing
        val_samples = train_samples[:1]
    raw_train, train_ids, skipped = encode_samples(train_samples)
    raw_val, val_ids, skipped_val = encode_samples(val_samples)

    resume = torch.load(ckpt_path, weights_only=False) if ckpt_path.exists() else None
    start_model, start_stats = None, None  # an installed auto-encoder to start from (init_from_models)
    if cfg.init_from_models and not resume:
        from model_export.ae.export import installed_autoencoder

        start_model, start_stats = installed_autoencoder(cfg.init_from_models)
    if resume:
        stats = FeatureStatistics.from_json(resume["stats"])
    else:
        stats = start_stats if start_stats is not None else compute_statistics(list(raw_train))
    train_split = prepare_split(raw_train, train_ids, stats)
    val_split = prepare_split(raw_val, val_ids, stats)
    out_of_range = 0
    if cfg.max_standardized_value > 0:
        train_split, left_out = within_range(train_split, cfg.max_standardized_value)
        val_split, left_out_val = within_range(val_split, cfg.max_standardized_value)
        out_of_range = len(left_out) + len(left_out_val)
        train_ids, val_ids = train_split.ids, val_split.ids
        dropped = set(left_out)
        train_samples = [s for s in train_samples if s.sample_id not in dropped]
        print(f"train ae: {len(left_out)} training and {len(left_out_val)} validation patterns left out, a standardized "
              f"feature beyond {cfg.max_standardized_value:g}")
    del raw_train, raw_val  # the standardized float32 splits are what training reads
    scales = loss_scales(stats)

    if resume:
        model_cfg = AutoEncoderConfig(**resume["model_config"])
    else:
        model_cfg = start_model.cfg if start_model is not None else cfg.model_config()
    model = start_model if start_model is not None else PatternAutoEncoder(model_cfg)
    drawn_train = drawn_val = None
    if cfg.drawn_codes:
        drawn_train, drawn_val = load_drawn_pairs(cfg.drawn_codes, stats, model_cfg.levels)
        print(f"train ae: {len(drawn_train.ids)} drawn pairs to train on, {len(drawn_val.ids)} held out")
    if (cfg.grow_decoder_to or cfg.grow_head_to or cfg.grow_latent_to) and not resume:
        if start_model is None:
            raise ValueError("grow_decoder_to, grow_head_to and grow_latent_to grow an installed auto-encoder: name it "
                             "with init_from_models")
        grow_decoder(model, cfg.grow_decoder_to, cfg.grow_head_to)
        if cfg.grow_latent_to:
            grow_latent(model, cfg.grow_latent_to)
    if cfg.freeze_encoder and cfg.freeze_decoder:
        raise ValueError("freeze_encoder and freeze_decoder together leave nothing to train")
    if cfg.freeze_encoder:
        model.encoder.requires_grad_(False)
    if cfg.freeze_decoder:
        model.decoder.requires_grad_(False)
    frozen_rows = []  # parameters trained only past their first rows (the base codes' rows of `to_latent`)
    if cfg.freeze_base_codes:
        if not model_cfg.base_groups:
            raise ValueError("freeze_base_codes keeps the base codes of a grown latent: grow it with grow_latent_to")
        model.encoder.requires_grad_(False)
        base_rows = model_cfg.base_groups * model_cfg.latent_dim
        for param in (model.encoder.to_latent.weight, model.encoder.to_latent.bias):
            param.requires_grad_(True)
            param.register_hook(lambda grad, rows=base_rows: torch.cat([torch.zeros_like(grad[:rows]), grad[rows:]]))
            frozen_rows.append(param)
    trained = [p for p in model.parameters() if p.requires_grad]
    # Weight decay would shrink the frozen rows, which get no gradient: their parameters are not decayed.
    decayed = [p for p in trained if not any(p is q for q in frozen_rows)]
    # One group unless rows are frozen: the optimizer state of a checkpoint written before holds one group, and
    # resuming it into two would fail.
    groups = [{"params": decayed}] + ([{"params": frozen_rows, "weight_decay": 0.0}] if frozen_rows else [])
    optimizer = torch.optim.AdamW(groups, lr=cfg.learning_rate, weight_decay=cfg.weight_decay)
    step, history, elapsed_before = 0, [], 0.0
    if resume:
        model.load_state_dict(resume["model"])
        optimizer.load_state_dict(resume["optimizer"])
        step, history, elapsed_before = resume["step"], resume["history"], resume.get("elapsed_s", 0.0)

    def save():
        torch.save({
            "model": model.state_dict(), "optimizer": optimizer.state_dict(), "step": step,
            "config": asdict(cfg), "model_config": model_cfg.to_dict(), "history": history,
            "stats": stats.to_json(), "train_ids_sha256": ids_hash(train_samples), "train_ids": train_ids,
            "val_ids": val_ids, "elapsed_s": elapsed_before + (time.time() - started),
        }, ckpt_path)

    def validation() -> dict[str, float]:
        val = evaluate_split(model, val_split, scales, cfg)
        if model_cfg.base_groups:  # a grown latent: how far its base codes alone decode
            val["base_edge_vector_cm"] = evaluate_split(model, val_split, scales, cfg, True)["edge_vector_cm"]
        if cfg.code_noise:  # how far codes missed as a denoiser misses them decode
            val["moved_edge_vector_cm"] = evaluate_split(model, val_split, scales, cfg, moved=True)["edge_vector_cm"]
        if drawn_val is not None and drawn_val.ids:  # how far held-out drawn codes decode from their patterns
            val["drawn_edge_vector_cm"] = evaluate_split(model, drawn_val, scales, cfg)["edge_vector_cm"]
        return val

    started = time.time()
    generator = torch.Generator().manual_seed(cfg.seed + step)
    progress = tqdm(total=cfg.max_steps, initial=step, desc="train ae", unit="step")
    running: dict[str, float] = {}
    running_steps = 0  # the steps summed in `running`: a resumed run's first window starts between evaluations
    model.train()
    while step < cfg.max_steps and (elapsed_before + time.time() - started) / 60 < cfg.max_minutes:
        index = torch.randint(len(train_ids), (cfg.batch_size,), generator=generator)
        x, pairs = train_split.features[index], train_split.pairs[index]
        for group in optimizer.param_groups:
            group["lr"] = learning_rate(cfg, step)
        kept = None
        if cfg.extra_group_dropout > 0:
            kept = (torch.rand(len(x), generator=generator) >= cfg.extra_group_dropout).float()  # (B,)
        moves = None
        if cfg.code_noise and cfg.code_noise_share > 0:
            noisy = (torch.rand(len(x), generator=generator) < cfg.code_noise_share).float()  # (B,)
            moves = code_moves(x, model_cfg, cfg.code_noise, noisy * 2.0 * torch.rand(len(x), generator=generator), generator)
        if drawn_train is not None:  # the last drawn_share of the batch: drawn codes and their patterns
            drawn = torch.randint(len(drawn_train.ids), (int(round(cfg.drawn_share * len(x))),), generator=generator)
            clean = len(x) - len(drawn)
            pred, _ = model(x[:clean], None if kept is None else kept[:clean], None if moves is None else moves[:clean])
            pred = torch.cat([pred, model.decoder(drawn_train.codes[drawn])])  # (B, 1443, 29)
            x = torch.cat([x[:clean], drawn_train.features[drawn]])
            pairs = _padded_pairs(pairs[:clean], drawn_train.pairs[drawn])
        else:
            pred, _ = model(x, kept, moves)
        losses = autoencoder_losses(pred, x, pairs, weights=cfg.loss_weights, **scales)
        optimizer.zero_grad(set_to_none=True)
        losses["loss"].backward()
        torch.nn.utils.clip_grad_norm_(trained, 1.0)
        optimizer.step()
        step += 1
        for key, value in losses.items():
            running[key] = running.get(key, 0.0) + float(value.detach())
        running_steps += 1
        progress.update(1)
        if step % cfg.eval_interval == 0 or step == cfg.max_steps:
            history.append({"split": "train", "step": step, **{k: v / running_steps for k, v in running.items()}})
            running, running_steps = {}, 0
            val = validation()
            history.append({"split": "val", "step": step, **val})
            progress.set_postfix(val_loss=f"{val['loss']:.4f}", edge_cm=f"{val['edge_vector_cm']:.3f}")
            save()
            plot_history(history, cfg.plot_path)
    progress.close()
    val = validation()
    history.append({"split": "val", "step": step, **val})
    save()
    plot_history(history, cfg.plot_path)
    summary = {"steps": step, "train_patterns": len(train_ids), "val_patterns": len(val_ids),
               "skipped": len(skipped) + len(skipped_val), "out_of_range": out_of_range,
               "minutes": (elapsed_before + time.time() - started) / 60, **val}
    print("summary: " + ", ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in summary.items()))
    return summary
