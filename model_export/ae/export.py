"""Export of a trained auto-encoder checkpoint to ONNX under service/models/, with its manifest entry."""

from __future__ import annotations

import datetime
from pathlib import Path

import numpy as np
import torch

from model_export.ae.model import AutoEncoderConfig, PatternAutoEncoder
from service.inference.autoencoder import AUTOENCODER, entry_latent_space, quantize_latent, reference_file
from service.inference.models import MODEL_DIR, read_manifest, sha256_of, write_manifest, set_model_entry
from service.pattern.representation import MAX_EDGES, NUM_FEATURES, NUM_SLOTS
from service.pattern.standardization import FeatureStatistics

ENCODER_FILE, DECODER_FILE, STATS_FILE = "ae_encoder.onnx", "ae_decoder.onnx", "ae_statistics.json"
ENCODER_INT8_FILE, DECODER_INT8_FILE = "ae_encoder_int8.onnx", "ae_decoder_int8.onnx"
# What stays float in the int8 files. The decoder's output head: quantizing it as well cost 0.008 cm of Panel
# L2 and saved no time, and one scale per tensor everywhere cost 43 points of Stitch Acc (flags are read by
# sign, stitch tags by distance). The encoder's input embedding and its projection to the latent: with them
# int8 too, 0.39% of the codes moved off the float encoder's (some by more than one level), with them float
# 0.14% (each by one level, at a rounding boundary). docs/results.md has the figures.
FLOAT_HEAD_PREFIX = "/to_edges/"
ENCODER_FLOAT_PREFIXES = ("/encoder/panel_embed/", "/encoder/to_latent/")


class BoundedEncoder(torch.nn.Module):
    """The encoder with the FSQ bound: tanh(z), rounded by the runtime."""

    def __init__(self, model: PatternAutoEncoder):
        super().__init__()
        self.encoder = model.encoder

    def forward(self, edge_features: torch.Tensor) -> torch.Tensor:
        return torch.tanh(self.encoder(edge_features))  # (B, T, d)


def load_checkpoint(path: str | Path) -> tuple[PatternAutoEncoder, dict]:
    ckpt = torch.load(path, map_location="cpu", weights_only=False)
    model = PatternAutoEncoder(AutoEncoderConfig(**ckpt["model_config"]))
    model.load_state_dict(ckpt["model"])
    return model.eval(), ckpt


def export_onnx(model: PatternAutoEncoder, out_dir: str | Path, encoder: bool = True, decoder: bool = True) -> tuple[Path, Path]:
    """Write the encoder and decoder ONNX files (dynamic batch; either left out where its flag is False) and return
    their paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    cfg = model.cfg
    features = torch.zeros(2, NUM_SLOTS * MAX_EDGES, NUM_FEATURES)
    latent = torch.zeros(2, cfg.latent_tokens, cfg.latent_dim)
    encoder_path, decoder_path = out_dir / ENCODER_FILE, out_dir / DECODER_FILE
    with torch.no_grad():
        if encoder:
            torch.onnx.export(BoundedEncoder(model), (features,), str(encoder_path), input_names=["edge_features"],
                              output_names=["bounded"], dynamic_axes={"edge_features": {0: "batch"}, "bounded": {0: "batch"}},
                              opset_version=17, dynamo=False)
        if decoder:
            torch.onnx.export(model.decoder, (latent,), str(decoder_path), input_names=["latent"],
                              output_names=["edge_outputs"], dynamic_axes={"latent": {0: "batch"}, "edge_outputs": {0: "batch"}},
                              opset_version=17, dynamo=False)
    return encoder_path, decoder_path


def quantize_blocks(float_path: str | Path, out_path: str | Path, float_prefixes: tuple[str, ...]) -> Path:
    """A model with int8 weights (one scale per output channel) and dynamically quantized activations in its
    weight products, except those whose node names start with one of `float_prefixes`: about half the time of
    the auto-encoder's transformer blocks on a CPU with VNNI (docs/results.md).

    The weights use 7 of their 8 bits (`reduce_range`): on x86 CPUs without VNNI (AVX2 only), onnxruntime's
    u8 x s8 products add pairs in 16 bits, which saturate with full-range weights. On such a machine (session 11)
    the full-range files gave Panel L2 1.950 cm and Stitch Acc 97.50% on the validation split against 1.634 cm and
    98.15% in float; the 7-bit ones 1.649 cm and 98.18%."""
    import onnx
    from onnxruntime.quantization import QuantType, quantize_dynamic

    graph = onnx.load(str(float_path)).graph
    kept = [node.name for node in graph.node if node.op_type in ("MatMul", "Gemm") and node.name.startswith(float_prefixes)]
    quantize_dynamic(str(float_path), str(out_path), weight_type=QuantType.QInt8, per_channel=True, reduce_range=True,
                     nodes_to_exclude=kept)
    return Path(out_path)


def quantize_decoder(float_path: str | Path, out_path: str | Path) -> Path:
    """The decoder's blocks int8, its output head float: Panel L2 and Stitch Acc within 0.01 cm and 0.01 points."""
    return quantize_blocks(float_path, out_path, (FLOAT_HEAD_PREFIX,))


def quantize_encoder(float_path: str | Path, out_path: str | Path) -> Path:
    """The encoder's blocks int8, its input embedding and latent projection float: 99.86% of the codes are the
    float encoder's, the others one level away."""
    return quantize_blocks(float_path, out_path, ENCODER_FLOAT_PREFIXES)


def quantized_files(model_dir: str | Path) -> dict[str, dict]:
    """The manifest's network files: the int8 encoder and decoder the service runs, quantized now from the
    float ones, which stay beside them (`encoder_float`, `decoder_float`) as the reference: torch parity,
    fine-tunes and the generator's training latents use them."""
    model_dir = Path(model_dir)
    files = {}
    for role, float_name, int8_name, quantize in (("encoder", ENCODER_FILE, ENCODER_INT8_FILE, quantize_encoder),
                                                  ("decoder", DECODER_FILE, DECODER_INT8_FILE, quantize_decoder)):
        float_path = model_dir / float_name
        int8_path = quantize(float_path, model_dir / int8_name)
        files[role] = {"path": int8_path.name, "sha256": sha256_of(int8_path)}
        files[f"{role}_float"] = {"path": float_path.name, "sha256": sha256_of(float_path)}
    return files


def requantize(model_dir: str | Path = MODEL_DIR) -> dict:
    """Quantize the installed float encoder and decoder again and record all four files in the manifest (no
    checkpoint needed)."""
    manifest = read_manifest(model_dir)
    entry = manifest["models"][AUTOENCODER]
    entry["files"].update(quantized_files(model_dir))
    set_model_entry(AUTOENCODER, entry, model_dir)
    return entry


def export_autoencoder(ckpt_path: str | Path, model_dir: str | Path = MODEL_DIR, version: str = "1.0.0",
                       metrics: dict | None = None) -> dict:
    """Export a checkpoint into `model_dir` (the float encoder and decoder and their int8 versions) and record
    it in the manifest; returns the manifest entry."""
    model, ckpt = load_checkpoint(ckpt_path)
    train_config = ckpt["config"]
    # A fine-tune of one half keeps the other half's installed files, byte for byte: the generator's latent space is
    # named by the float encoder's sha256, and an export of the same weights by another torch writes other bytes
    # (session 11: 1.1.1's encoder exported again differed), which would make the installed generator refuse it.
    kept = {role: bool(ckpt["config"].get(f"freeze_{role}")) and (Path(model_dir) / name).exists()
            for role, name in (("encoder", ENCODER_FILE), ("decoder", DECODER_FILE))}
    for role, keep in kept.items():
        if keep:
            check_network_file(model, Path(model_dir) / (ENCODER_FILE if role == "encoder" else DECODER_FILE), role)
    # A grown latent whose base codes stayed frozen (`freeze_base_codes`) writes the installed encoder's codes in
    # each slot's first groups: its latent space is the parent's, which its generator draws, and its files are new.
    grown = bool(train_config.get("freeze_base_codes")) and (Path(model_dir) / ENCODER_FILE).exists()
    if grown:
        check_network_file(model, Path(model_dir) / ENCODER_FILE, "encoder", base_groups=model.cfg.base_groups)
    parent = read_manifest(model_dir)["models"].get(AUTOENCODER) if any(kept.values()) or grown else None
    export_onnx(model, model_dir, encoder=not kept["encoder"], decoder=not kept["decoder"])
    stats = FeatureStatistics.from_json(ckpt["stats"])
    stats.save(Path(model_dir) / STATS_FILE)
    entry = {
        "name": AUTOENCODER,
        "version": version,
        "exported": datetime.date.today().isoformat(),
        "files": {
            "statistics": {"path": STATS_FILE, "sha256": sha256_of(Path(model_dir) / STATS_FILE)},
            **quantized_files(model_dir),
        },
        "latent_shape": [model.cfg.latent_tokens, model.cfg.latent_dim],
        "levels": model.cfg.levels,
        "max_edges": MAX_EDGES,
        "model_config": model.cfg.to_dict(),
        "training": {
            "steps": ckpt["step"], "minutes": round(ckpt.get("elapsed_s", 0.0) / 60, 1),
            "data_dirs": train_config["data_dirs"], "train_patterns": len(ckpt["train_ids"]),
            "validation_patterns": len(ckpt["val_ids"]), "train_ids_sha256": ckpt["train_ids_sha256"],
            "config": {k: v for k, v in train_config.items() if k not in ("data_dirs",)},
        },
        "metrics": metrics or {},
    }
    if parent is not None:
        # The fine-tuned half reads or writes the parent's codes: the latent space, and the codes that hold a slot
        # empty in it (which the generator learned), stay the parent's.
        entry["latent_space"] = entry_latent_space(parent)
        entry["fine_tuned_from"] = {"version": parent["version"],
                                    "kept": [role for role, keep in kept.items() if keep] + (["base codes"] if grown else []),
                                    "metrics": parent.get("metrics", {})}
        if "fine_tuned_from" in parent:  # the lineage, parent by parent
            entry["fine_tuned_from"]["fine_tuned_from"] = parent["fine_tuned_from"]
        if "empty_slot_latent" in parent:
            entry["empty_slot_latent"] = parent["empty_slot_latent"]
    set_model_entry(AUTOENCODER, entry, model_dir)
    return export_decoder_gradient(model_dir, model, stats)


def export_decoder_gradient(model_dir: str | Path = MODEL_DIR, model: PatternAutoEncoder | None = None,
                            stats: FeatureStatistics | None = None) -> dict:
    """Write the decoder's gradient graph (`model_export/ae/gradient.py`) of `model` (default: the installed
    auto-encoder, rebuilt from its float files) into `model_dir` and record it in the manifest entry, with its
    parity against torch's autograd: what /encode and reconstruction search codes with. Returns the entry."""
    from model_export.ae.gradient import GRADIENT_FILE, REFINEMENT_LOSS_WEIGHTS, TAG_WEIGHT, export_gradient

    if model is None:
        model, stats = installed_autoencoder(model_dir)
    parity_figures = export_gradient(model, stats, Path(model_dir) / GRADIENT_FILE)
    manifest = read_manifest(model_dir)
    entry = manifest["models"][AUTOENCODER]
    entry["files"]["decoder_gradient"] = {"path": GRADIENT_FILE, "sha256": sha256_of(Path(model_dir) / GRADIENT_FILE)}
    entry["code_search"] = {"loss_weights": list(REFINEMENT_LOSS_WEIGHTS), "tag_weight": TAG_WEIGHT, "parity": parity_figures,
                            "exported": datetime.date.today().isoformat()}
    write_manifest(manifest, model_dir)
    return entry


def check_network_file(model: PatternAutoEncoder, path: str | Path, role: str, atol: float = 1e-4,
                       base_groups: int = 0) -> None:
    """Raise unless the ONNX file of `role` ("encoder" or "decoder") computes the checkpoint's network (the bounded
    latent, or the decoder's output, within `atol` on a fixed random input): a frozen half kept from the installed
    files must be the one the other half was trained with. `base_groups` > 0: the file is the encoder whose latent the
    checkpoint grew from, whose codes the checkpoint writes in each slot's first `base_groups` groups."""
    import onnxruntime as ort

    rng = np.random.default_rng(0)
    if role == "encoder":
        x = rng.standard_normal((1, NUM_SLOTS * MAX_EDGES, NUM_FEATURES)).astype(np.float32)
        network, feed = lambda t: torch.tanh(model.encoder(t)), "edge_features"
    else:
        x = quantize_latent(np.tanh(rng.standard_normal((1, model.cfg.latent_tokens, model.cfg.latent_dim))),
                            model.cfg.levels).astype(np.float32)
        network, feed = model.decoder, "latent"
    with torch.no_grad():
        expected = network(torch.from_numpy(x)).numpy()
    if base_groups:
        cfg = model.cfg
        expected = expected.reshape(1, NUM_SLOTS, cfg.groups, cfg.latent_dim)[:, :, :base_groups].reshape(1, -1, cfg.latent_dim)
    mismatch = (f"{path} is not the frozen {role} of this checkpoint: export into a folder that holds "
                "the auto-encoder it was fine-tuned from")
    try:
        got = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"]).run(None, {feed: x})[0]
    except Exception as error:  # noqa: BLE001 - onnxruntime refusing the input (another network's shapes) is a mismatch too
        raise ValueError(f"{mismatch} ({error})") from error
    if got.shape != expected.shape or np.abs(got - expected).max() > atol:
        raise ValueError(mismatch)


def parity(model: PatternAutoEncoder, encoder_path: str | Path, decoder_path: str | Path, features: np.ndarray) -> dict:
    """Max |torch - onnx| of the bounded latent and the decoder output, and whether the codes agree."""
    import onnxruntime as ort

    x = torch.from_numpy(features.astype(np.float32))
    with torch.no_grad():
        bounded_torch = torch.tanh(model.encoder(x)).numpy()
        codes = quantize_latent(bounded_torch, model.cfg.levels)
        out_torch = model.decoder(torch.from_numpy(codes.astype(np.float32))).numpy()
    encoder = ort.InferenceSession(str(encoder_path), providers=["CPUExecutionProvider"])
    decoder = ort.InferenceSession(str(decoder_path), providers=["CPUExecutionProvider"])
    bounded_onnx = encoder.run(None, {"edge_features": x.numpy()})[0]
    codes_onnx = quantize_latent(bounded_onnx, model.cfg.levels)
    out_onnx = decoder.run(None, {"latent": codes.astype(np.float32)})[0]
    return {
        "encoder_max_abs": float(np.abs(bounded_torch - bounded_onnx).max()),
        "decoder_max_abs": float(np.abs(out_torch - out_onnx).max()),
        "codes_identical": bool(np.array_equal(codes, codes_onnx)),
    }


def load_onnx_weights(module: torch.nn.Module, onnx_path: str | Path, prefix: str = "") -> None:
    """Set a module's parameters from the ONNX file it was exported from (the training checkpoint is not
    committed; the ONNX files are). `torch.onnx.export` keeps the names of biases, norms, embeddings and the
    attention's output projection (`prefix` + the parameter's name), and stores every other Linear weight and
    the attention's input projection transposed, as an unnamed MatMul constant, in forward order: the order in
    which `named_parameters` lists them. Shapes are checked one by one; callers check parity as well."""
    import onnx
    from onnx import numpy_helper

    graph = onnx.load(str(onnx_path)).graph
    values = {init.name: numpy_helper.to_array(init) for init in graph.initializer}
    products = [values[node.input[1]] for node in graph.node if node.op_type == "MatMul" and node.input[1] in values]
    named = [(name, parameter) for name, parameter in module.named_parameters() if prefix + name in values]
    unnamed = [(name, parameter) for name, parameter in module.named_parameters() if prefix + name not in values]
    if len(unnamed) != len(products):
        raise ValueError(f"{onnx_path}: {len(products)} weight products for {len(unnamed)} unnamed parameters")
    state = {name: values[prefix + name] for name, _ in named}
    state.update({name: weight.T for (name, _), weight in zip(unnamed, products)})
    for name, parameter in module.named_parameters():
        if tuple(state[name].shape) != tuple(parameter.shape):
            raise ValueError(f"{onnx_path}: {name} is {tuple(state[name].shape)} there, {tuple(parameter.shape)} here")
    module.load_state_dict({name: torch.from_numpy(np.array(value, dtype=np.float32)) for name, value in state.items()})


def empty_slot_latent(autoencoder, samples: list) -> tuple[np.ndarray, int]:
    """The latent of an empty slot in an auto-encoder's latent space, (39 G, d): per value, the commonest code among
    the slot's groups in the encoder's codes of these patterns where the slot is empty (an empty slot's codes vary a
    little with the rest of the garment: mean spread 0.01 of a level on 300 training patterns of 1.2.0). Returns it
    and the patterns used."""
    from service.pattern.panel_slots import occupied_slots

    codes, filled = [], []
    for sample in samples:
        spec = sample.load_pattern()
        codes.append(autoencoder.encode_latent(spec).reshape(NUM_SLOTS, -1))  # (39, G d)
        filled.append(occupied_slots(spec.pattern.panels))
    codes, filled = np.stack(codes), np.stack(filled)  # (N, 39, G d), (N, 39)
    empty = np.zeros(codes.shape[1:], dtype=np.float32)
    for slot in range(NUM_SLOTS):
        rows = codes[~filled[:, slot], slot]  # (M, G d)
        if not len(rows):
            continue  # a slot every pattern fills stays at 0, the middle code
        for j in range(rows.shape[1]):
            values, counts = np.unique(rows[:, j], return_counts=True)
            empty[slot, j] = values[counts.argmax()]
    return empty.reshape(autoencoder.latent_shape), len(samples)


def export_empty_slot(model_dir: str | Path = MODEL_DIR, data: str | Path = "../shared/data/garmentcodedata", patterns: int = 400) -> dict:
    """Record the installed auto-encoder's empty-slot latent (`empty_slot_latent` over the first `patterns` training
    patterns of `data`, through the float encoder: the codes the generator learned) in its manifest entry, where
    the sampler reads it to hold a slot empty. Returns the entry. An export of the auto-encoder writes a new entry
    without it: run this again after one."""
    from model_export.data import find_samples, split_samples
    from service.inference.autoencoder import PatternAutoEncoderRuntime

    autoencoder = PatternAutoEncoderRuntime(model_dir, reference=True)
    train, _ = split_samples(find_samples(data))
    if not train:
        raise ValueError(f"no training patterns in {data}")
    empty, used = empty_slot_latent(autoencoder, train[:patterns])
    manifest = read_manifest(model_dir)
    entry = manifest["models"][AUTOENCODER]
    entry["empty_slot_latent"] = {"patterns": used, "data": str(data), "exported": datetime.date.today().isoformat(),
                                  "codes": empty.reshape(-1).tolist()}
    write_manifest(manifest, model_dir)
    return entry


def installed_autoencoder(model_dir: str | Path = MODEL_DIR) -> tuple[PatternAutoEncoder, FeatureStatistics]:
    """The installed auto-encoder as a torch model (from its float ONNX files) with its statistics."""
    entry = read_manifest(model_dir)["models"][AUTOENCODER]
    files = entry["files"]
    model = PatternAutoEncoder(AutoEncoderConfig(**entry["model_config"])).eval()
    load_onnx_weights(model.encoder, Path(model_dir) / reference_file(files, "encoder")["path"], prefix="encoder.")
    load_onnx_weights(model.decoder, Path(model_dir) / reference_file(files, "decoder")["path"])
    return model, FeatureStatistics.load(Path(model_dir) / files["statistics"]["path"])


def write_metrics(model_dir: str | Path, metrics: dict, key: str = "metrics") -> None:
    manifest = read_manifest(model_dir)
    manifest["models"][AUTOENCODER][key] = metrics
    write_manifest(manifest, model_dir)


