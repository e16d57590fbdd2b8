"""The auto-encoder's training code on a tiny configuration: quantization, losses, training, resumption, export parity."""

import numpy as np
import pytest
import torch
import yaml

from conftest import make_skirt_document
from model_export.ae.export import (
    ENCODER_FLOAT_PREFIXES, FLOAT_HEAD_PREFIX, export_onnx, parity, quantize_decoder, quantize_encoder,
)
from model_export.ae.losses import autoencoder_losses, closed_loop_vertex_errors
from model_export.ae.model import AE_Tiny, PatternAutoEncoder, fsq
from model_export.ae.train import PreparedSplit, TrainConfig, stitch_pair_rows, train, within_range
from service.pattern import representation as rep
from service.pattern.spec import parse_specification
from service.pattern.standardization import compute_statistics, standardize


def test_fsq_values_lie_on_the_five_level_grid_with_a_straight_through_gradient():
    z = torch.linspace(-4, 4, 101, requires_grad=True)
    q = fsq(z, 2)
    grid = torch.round(q.detach() * 2) / 2
    assert set(torch.unique(grid).tolist()) == {-1.0, -0.5, 0.0, 0.5, 1.0}
    assert (q.detach() - grid).abs().max() < 1e-6  # b + (q - b) is q up to float rounding
    q.sum().backward()
    np.testing.assert_allclose(z.grad.numpy(), (1 - torch.tanh(z) ** 2).detach().numpy(), rtol=1e-5, atol=1e-6)


def _skirt_batch():
    raw = rep.encode_pattern(parse_specification(make_skirt_document())).edge_features
    stats = compute_statistics([raw])
    x = torch.from_numpy(standardize(raw, stats).astype(np.float32))[None]
    pairs = torch.from_numpy(stitch_pair_rows(raw))[None]
    return x, pairs, torch.tensor(stats.std[0:2], dtype=torch.float32)


def test_losses_vanish_on_the_ground_truth_except_the_flag_entropy():
    x, pairs, vector_std = _skirt_batch()
    logits = x.clone()
    logits[..., rep.BINARY_COLUMNS] = x[..., rep.BINARY_COLUMNS] * 30.0  # confident, right flags
    losses = autoencoder_losses(logits, x, pairs, vector_std)
    assert losses["rec"] < 1e-9 and losses["panel"] < 1e-9 and losses["stitch"] < 1e-9 and losses["bce"] < 1e-6


def test_an_open_loop_and_split_stitch_cost_something():
    x, pairs, vector_std = _skirt_batch()
    pred = x.clone()
    pred[0, 24 * 37, 0] += 0.5  # one edge of skirt_front longer: its loop opens
    row_a = int(pairs[0, 0, 0])
    pred[0, row_a, 11:14] += 0.3  # one side of a stitch moves
    losses = autoencoder_losses(pred, x, pairs, vector_std)
    assert losses["panel"] > 0 and losses["stitch"] > 0


def test_the_vertex_loss_sees_the_vertices_where_the_loop_repair_puts_them():
    """closed_loop_vertex_errors is the decoder's loop repair (`postprocess`) in torch: perturbed edge vectors, repaired,
    put each vertex exactly where it says, against the truth's."""
    from service.pattern.postprocess import repair_edge_features

    truth = rep.encode_pattern(parse_specification(make_skirt_document())).edge_features  # (R, 29) cm
    rng = np.random.default_rng(0)
    real = truth[:, rep.EDGE_MASK] > 0
    decoded = truth.copy()
    decoded[real, 0:2] += rng.normal(0, 1.5, (int(real.sum()), 2))  # a decoder's cm-size errors, loops left open
    repaired = repair_edge_features(decoded, untangle=False)
    shape = (1, rep.NUM_SLOTS, -1, 2)
    vertices = lambda f: np.cumsum(np.where(real[:, None], f[:, 0:2], 0.0).reshape(shape), axis=2)  # noqa: E731
    expected = vertices(repaired) - vertices(truth)  # (1, 39, E, 2) cm
    errors = torch.from_numpy((decoded[:, 0:2] - truth[:, 0:2]).reshape(shape))
    lengths = torch.from_numpy(np.linalg.norm(decoded[:, 0:2], axis=1).reshape(shape[:-1]))  # the repair spreads by these
    got = closed_loop_vertex_errors(errors, lengths, torch.from_numpy(real.reshape(shape[:-1]).astype(np.float64)))
    np.testing.assert_allclose(got.numpy(), expected, atol=1e-9)
    assert np.abs(expected).max() > 1.0  # the test is not trivially 0


def test_the_vertex_loss_is_off_unless_weighted_and_zero_on_the_truth():
    x, pairs, vector_std = _skirt_batch()
    stats = compute_statistics([rep.encode_pattern(parse_specification(make_skirt_document())).edge_features])
    vector_mean = torch.tensor(stats.mean[0:2], dtype=torch.float32)
    pred = x.clone()
    pred[0, 24 * 37 + 1, 0:2] += 0.2  # one edge of skirt_front off: every vertex after it moves
    off = autoencoder_losses(pred, x, pairs, vector_std)
    on = autoencoder_losses(pred, x, pairs, vector_std, (5.0, 1.0, 1.0, 1.0, 2.0), vector_mean)
    assert "vertex" not in off and on["vertex"] > 0
    assert torch.isclose(on["loss"], off["loss"] + 2.0 * on["vertex"])
    assert autoencoder_losses(x, x, pairs, vector_std, (5.0, 1.0, 1.0, 1.0, 2.0), vector_mean)["vertex"] < 1e-12


def test_the_placement_loss_is_a_panels_translation_error_in_cm_and_off_unless_weighted():
    """A whole panel moved by (dx, dy, dz) cm costs ((d / 10 cm)^2 summed) over the pattern's panels; its edge rows
    agree, so the panel mean is the move itself."""
    x, pairs, vector_std = _skirt_batch()
    translation_std = torch.tensor([10.0, 20.0, 40.0])
    rows = slice(24 * 37, 25 * 37)  # skirt_front's slot
    real = x[0, rows, rep.EDGE_MASK] > 0
    move_cm = torch.tensor([3.0, -4.0, 2.0])
    pred = x.clone()
    pred[0, rows, rep.TRANSLATION] += torch.where(real[:, None], move_cm / translation_std, 0.0)
    weights = (5.0, 1.0, 1.0, 1.0, 0.0, 4.0)
    off = autoencoder_losses(pred, x, pairs, vector_std)
    on = autoencoder_losses(pred, x, pairs, vector_std, weights, translation_std=translation_std)
    panels = int((x[0, :, rep.EDGE_MASK] > 0).reshape(rep.NUM_SLOTS, -1).any(-1).sum())
    assert "placement" not in off and "vertex" not in on
    assert torch.isclose(on["placement"], ((move_cm / 10.0) ** 2).sum() / panels)
    assert torch.isclose(on["loss"], off["loss"] + 4.0 * on["placement"])
    assert autoencoder_losses(x, x, pairs, vector_std, weights, translation_std=translation_std)["placement"] < 1e-12


def _tiny_config(tmp_path, data_dir, steps, **overrides):
    config = {"data_dirs": [str(data_dir)], "out_dir": str(tmp_path / "run"), "model": "AE-Tiny", "batch_size": 4,
              "max_steps": steps, "eval_interval": 2, "warmup_steps": 1, "plot_path": str(tmp_path / "curves.png"),
              "validation_fraction": 0.5, **overrides}
    path = tmp_path / "ae.yaml"
    path.write_text(yaml.safe_dump(config))
    return TrainConfig.from_file(path)


def _write_samples(root, count):
    import json

    for k in range(count):
        folder = root / f"s{k:02d}"
        folder.mkdir(parents=True)
        document = make_skirt_document()
        document["pattern"]["panels"]["skirt_front"]["translation"][1] += k  # distinct samples
        (folder / f"s{k:02d}_specification.json").write_text(json.dumps(document))


def test_training_runs_checkpoints_plots_and_resumes(tmp_path):
    _write_samples(tmp_path / "data", 8)
    summary = train(_tiny_config(tmp_path, tmp_path / "data", 4))
    assert summary["steps"] == 4 and np.isfinite(summary["loss"])
    ckpt = torch.load(tmp_path / "run" / "ckpt.pt", weights_only=False)
    assert {"model", "optimizer", "step", "config", "history", "stats"} <= set(ckpt)
    assert (tmp_path / "curves.png").stat().st_size > 0
    resumed = train(_tiny_config(tmp_path, tmp_path / "data", 6))
    assert resumed["steps"] == 6
    assert torch.load(tmp_path / "run" / "ckpt.pt", weights_only=False)["step"] == 6


def test_a_resumed_run_averages_its_first_training_window_over_the_steps_it_ran(tmp_path, monkeypatch):
    import model_export.ae.train as ae_train

    real_losses = ae_train.autoencoder_losses

    def with_probe(*args, **kwargs):  # a term worth exactly 1 at every step: each window's mean must be 1
        return {**real_losses(*args, **kwargs), "probe": torch.tensor(1.0)}

    monkeypatch.setattr(ae_train, "autoencoder_losses", with_probe)
    _write_samples(tmp_path / "data", 8)
    train(_tiny_config(tmp_path, tmp_path / "data", 3))  # windows end at steps 2 and 3 (eval_interval 2)
    train(_tiny_config(tmp_path, tmp_path / "data", 6))  # resumed at 3: its first window is step 4 alone
    history = torch.load(tmp_path / "run" / "ckpt.pt", weights_only=False)["history"]
    windows = [(h["step"], h["probe"]) for h in history if h["split"] == "train"]
    assert [step for step, _ in windows] == [2, 3, 4, 6]
    assert all(probe == pytest.approx(1.0) for _, probe in windows)


def test_training_with_the_vertex_and_placement_losses_weighted_records_them(tmp_path):
    _write_samples(tmp_path / "data", 8)
    train(_tiny_config(tmp_path, tmp_path / "data", 2, loss_weights=[5.0, 1.0, 1.0, 1.0, 2.0, 3.0]))
    history = torch.load(tmp_path / "run" / "ckpt.pt", weights_only=False)["history"]
    for term in ("vertex", "placement"):
        assert all(np.isfinite(row[term]) for row in history if term in row)
        assert any(term in row for row in history if row.get("split") == "val")


def test_moved_codes_stay_on_the_grid_move_by_whole_levels_and_pass_the_gradient_straight():
    from model_export.ae.model import move_codes

    z_hat = torch.tensor([[[-1.0, -0.5, 0.0, 0.5, 1.0, 0.0]]], requires_grad=True)  # (1, 1, 6) levels -2..2
    moves = torch.tensor([[[1.0, -1.0, 2.0, 2.0, 1.0, 0.0]]])
    moved = move_codes(z_hat, 2, moves)
    # -2+1, -1-1, 0+2, 1+2 past the bound goes the other way (1-2), 2+1 goes the other way (2-1), 0 stays
    assert moved.detach().tolist() == [[[-0.5, -1.0, 1.0, -0.5, 0.5, 0.0]]]
    moved.sum().backward()
    assert z_hat.grad.tolist() == [[[1.0] * 6]]


def test_code_moves_touch_only_filled_slots_at_their_chances():
    from model_export.ae.train import code_moves
    from service.pattern.representation import NUM_SLOTS

    cfg = AE_Tiny()
    x, _, _ = _skirt_batch()  # (B, 1443, 29) standardized
    filled = (x[..., rep.EDGE_MASK] > 0).reshape(len(x), NUM_SLOTS, -1).any(-1).repeat_interleave(cfg.groups, 1)  # (B, 39 G)
    generator = torch.Generator().manual_seed(0)
    moves = code_moves(x.repeat(400, 1, 1), cfg, [0.3, 0.1], torch.ones(400 * len(x)), generator)  # (400 B, 39 G, d)
    filled = filled.repeat(400, 1)
    assert moves.shape == (400 * len(x), NUM_SLOTS * cfg.groups, cfg.latent_dim)
    assert (moves[~filled] == 0).all()  # empty slots keep their codes
    on = moves[filled].abs()
    assert set(on.unique().tolist()) == {0.0, 1.0, 2.0}
    assert abs(float((on == 1).float().mean()) - 0.3) < 0.03 and abs(float((on == 2).float().mean()) - 0.1) < 0.02
    assert (code_moves(x, cfg, [0.3, 0.1], torch.zeros(len(x)), generator) == 0).all()  # scale 0: the encoder's codes


def test_training_with_code_noise_validates_the_moved_codes_too(tmp_path):
    _write_samples(tmp_path / "data", 8)
    summary = train(_tiny_config(tmp_path, tmp_path / "data", 2, code_noise=[0.2, 0.05], code_noise_share=0.5))
    assert np.isfinite(summary["moved_edge_vector_cm"]) and np.isfinite(summary["edge_vector_cm"])
    history = torch.load(tmp_path / "run" / "ckpt.pt", weights_only=False)["history"]
    assert all("moved_edge_vector_cm" in h for h in history if h["split"] == "val")


def _drawn_codes_file(path, count=40):
    """A drawn-codes file of the skirt: random codes of the tiny latent beside the skirt's features."""
    from model_export.data import is_validation_id

    features = rep.encode_pattern(parse_specification(make_skirt_document())).edge_features.astype(np.float32)
    ids = [f"drawn{k}" for k in range(count) if not is_validation_id(f"drawn{k}")]
    cfg = AE_Tiny()
    codes = np.random.default_rng(0).integers(-cfg.levels, cfg.levels + 1, (len(ids), cfg.latent_tokens, cfg.latent_dim))
    np.savez(path, codes=codes.astype(np.int8), features=np.repeat(features[None], len(ids), 0), ids=np.array(ids))
    return path


def test_training_on_drawn_codes_decodes_them_and_validates_the_held_out_ones(tmp_path):
    from model_export.ae.train import DRAWN_HELD_OUT
    from model_export.data import is_validation_id

    _write_samples(tmp_path / "data", 8)
    drawn_file = _drawn_codes_file(tmp_path / "drawn.npz")
    ids = [str(i) for i in np.load(drawn_file)["ids"]]
    assert 0 < sum(is_validation_id(i, DRAWN_HELD_OUT) for i in ids) < len(ids)  # some pairs held out, most trained on
    summary = train(_tiny_config(tmp_path, tmp_path / "data", 2, drawn_codes=[str(drawn_file)], drawn_share=0.5))
    assert np.isfinite(summary["drawn_edge_vector_cm"]) and np.isfinite(summary["loss"])


def test_patterns_beyond_the_standardized_range_are_left_out_with_their_pairs():
    x, pairs, _ = _skirt_batch()
    wide = x.clone()
    wide[0, 0, 0] = 40.0  # one edge vector 40 standard deviations long: a panel metres wide
    split = PreparedSplit(["plain", "wide", "plain2"], torch.cat([x, wide, x]), torch.cat([pairs, pairs + 1, pairs]))
    kept, left_out = within_range(split, 16.5)
    assert kept.ids == ["plain", "plain2"] and left_out == ["wide"]
    assert torch.equal(kept.features, torch.cat([x, x])) and torch.equal(kept.pairs, torch.cat([pairs, pairs]))
    assert within_range(split, 50.0)[1] == []


def test_unknown_config_keys_are_rejected(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("batch_sise: 3\n")
    with pytest.raises(ValueError, match="batch_sise"):
        TrainConfig.from_file(path)


def test_onnx_export_matches_torch_before_rounding_and_in_the_codes(tmp_path):
    torch.manual_seed(0)
    model = PatternAutoEncoder(AE_Tiny()).eval()
    encoder_path, decoder_path = export_onnx(model, tmp_path)
    x, _, _ = _skirt_batch()
    features = np.concatenate([x.numpy(), np.random.default_rng(0).normal(size=x.shape).astype(np.float32)])
    result = parity(model, encoder_path, decoder_path, features)
    assert result["encoder_max_abs"] < 1e-4 and result["decoder_max_abs"] < 1e-4 and result["codes_identical"]


@pytest.mark.parametrize("role", ["encoder", "decoder"])
def test_int8_networks_quantize_their_blocks_keep_their_ends_float_and_stay_close(tmp_path, role):
    import onnx
    import onnxruntime as ort

    torch.manual_seed(0)
    model = PatternAutoEncoder(AE_Tiny()).eval()
    encoder_path, decoder_path = export_onnx(model, tmp_path)
    if role == "encoder":  # input embedding and latent projection float
        float_path, quantize, kept = encoder_path, quantize_encoder, ENCODER_FLOAT_PREFIXES
        inputs = {"edge_features": _skirt_batch()[0].numpy()}
    else:  # the output head float
        float_path, quantize, kept = decoder_path, quantize_decoder, (FLOAT_HEAD_PREFIX,)
        codes = np.random.default_rng(1).integers(-2, 3, (4, model.cfg.latent_tokens, model.cfg.latent_dim)) / 2
        inputs = {"latent": codes.astype(np.float32)}
    int8_path = quantize(float_path, tmp_path / "int8.onnx")
    graph = onnx.load(str(int8_path)).graph
    weights = {init.name for init in graph.initializer}
    float_weight_products = [n.name for n in graph.node if n.op_type in ("MatMul", "Gemm") and n.input[1] in weights]
    assert any(n.op_type == "MatMulInteger" for n in graph.node)  # the blocks' weights are int8
    assert all(any(name.startswith(prefix) for name in float_weight_products) for prefix in kept)
    assert all(name.startswith(kept) for name in float_weight_products)
    run = lambda path: ort.InferenceSession(str(path), providers=["CPUExecutionProvider"]).run(None, inputs)[0]  # noqa: E731
    exact, quantized = run(float_path), run(int8_path)
    assert quantized.shape == exact.shape
    assert np.abs(quantized - exact).max() < 0.05 * max(1.0, np.abs(exact).max())  # the encoder's values are in [-1, 1]


def _export_tiny_trained(tmp_path):
    """A tiny auto-encoder trained 2 steps into tmp_path/run and exported into tmp_path/models: (models, entry)."""
    from model_export.ae.export import export_autoencoder
    from service.inference.models import write_manifest

    _write_samples(tmp_path / "data", 4)
    train(_tiny_config(tmp_path, tmp_path / "data", 2))
    models = tmp_path / "models"
    models.mkdir()
    write_manifest({"models": {}}, models)
    return models, export_autoencoder(tmp_path / "run" / "ckpt.pt", models)


def test_export_writes_the_int8_networks_the_runtime_loads_and_requantize_repeats_them(tmp_path):
    from model_export.ae.export import DECODER_FILE, DECODER_INT8_FILE, ENCODER_FILE, ENCODER_INT8_FILE, load_checkpoint, requantize
    from service.inference.autoencoder import PatternAutoEncoderRuntime
    from service.inference.models import read_manifest
    from service.pattern.representation import encode_pattern
    from service.pattern.spec import parse_specification

    models, entry = _export_tiny_trained(tmp_path)
    files = entry["files"]
    assert files["decoder"]["path"] == DECODER_INT8_FILE and files["decoder_float"]["path"] == DECODER_FILE
    assert files["encoder"]["path"] == ENCODER_INT8_FILE and files["encoder_float"]["path"] == ENCODER_FILE
    runtime = PatternAutoEncoderRuntime(models)  # checks every file's sha256
    features = encode_pattern(parse_specification(make_skirt_document())).edge_features[None]
    assert runtime.decode_outputs(runtime.quantize(runtime.encode_features(features))).shape == features.shape
    # The reference runtime runs the float files, whose codes are the checkpoint's own.
    model, _ = load_checkpoint(tmp_path / "run" / "ckpt.pt")
    reference = PatternAutoEncoderRuntime(models, reference=True)
    x = standardize(features, reference.stats).astype(np.float32)
    assert parity(model, models / ENCODER_FILE, models / DECODER_FILE, x)["codes_identical"]
    import onnxruntime as ort

    float_bounded = ort.InferenceSession(str(models / ENCODER_FILE), providers=["CPUExecutionProvider"]).run(None, {"edge_features": x})[0]
    assert np.array_equal(reference.encode_features(features), float_bounded)
    assert not np.array_equal(runtime.encode_features(features), float_bounded)  # the service runs the int8 file
    again = requantize(models)
    assert again["files"] == entry["files"]  # the same bytes from the same float decoder
    assert read_manifest(models)["models"][runtime.name]["files"] == entry["files"]


def test_export_writes_the_decoders_gradient_which_matches_torchs_and_the_search_lowers_the_loss_with(tmp_path):
    from model_export.ae.export import load_checkpoint
    from model_export.ae.gradient import GRADIENT_FILE, refinement_loss
    from service.inference import code_search
    from service.inference.autoencoder import PatternAutoEncoderRuntime
    from service.pattern.representation import encode_pattern
    from service.pattern.spec import parse_specification

    models, entry = _export_tiny_trained(tmp_path)
    assert entry["files"]["decoder_gradient"]["path"] == GRADIENT_FILE
    assert max(entry["code_search"]["parity"].values()) < 1e-4
    runtime = PatternAutoEncoderRuntime(models)
    spec = parse_specification(make_skirt_document())
    features = encode_pattern(spec).edge_features
    bounded = runtime.encode_features(features[None])[0]
    codes = runtime.quantize(bounded)
    target = standardize(features, runtime.stats).astype(np.float32)

    # The ONNX graph's gradient and loss are torch autograd's, on a real pattern's codes
    model, ckpt = load_checkpoint(tmp_path / "run" / "ckpt.pt")
    codes_t, target_t = torch.tensor(codes[None]), torch.tensor(target[None])
    expected, (loss,) = torch.func.grad(refinement_loss(model, runtime.stats), has_aux=True)(
        codes_t, target_t, *[p.detach() for p in model.decoder.parameters()])
    got, got_loss = runtime.gradient.run(None, {"codes": codes[None], "target": target[None]})
    np.testing.assert_allclose(got, expected.numpy(), atol=1e-5)
    np.testing.assert_allclose(got_loss, [float(loss)], rtol=1e-4)

    # The search through it: the loss of the codes it keeps is the least it scored, never above the encoder's
    def gradient(c):
        g, value = runtime.gradient.run(None, {"codes": c[None], "target": target[None]})
        return g[0], float(value[0])

    searched, losses, _ = code_search.search_codes(gradient, bounded, runtime.levels, steps=20)
    assert min(losses) < losses[0] and gradient(searched)[1] == min(losses)
    np.testing.assert_array_equal(runtime.search_codes(features, bounded, 20)[0], searched)
    # encode_latent keeps, of the encoder's and the searched codes, those that decode closer to the pattern
    assert any(np.array_equal(runtime.encode_latent(spec, 20), c) for c in (codes, searched))
    np.testing.assert_array_equal(runtime.encode_latent(spec), codes)


def test_a_decoder_fine_tune_starts_from_the_installed_onnx_and_keeps_the_codes(tmp_path):
    from model_export.ae.export import installed_autoencoder

    models, _ = _export_tiny_trained(tmp_path)
    start, stats = installed_autoencoder(models)
    original = torch.load(tmp_path / "run" / "ckpt.pt", weights_only=False)["model"]
    for name, value in start.state_dict().items():  # the ONNX files give back the checkpoint's weights
        assert torch.allclose(value, original[name], atol=1e-7), name

    (tmp_path / "fine").mkdir()
    config = _tiny_config(tmp_path / "fine", tmp_path / "data", 3)
    config.init_from_models, config.freeze_encoder = str(models), True
    train(config)
    tuned = torch.load(tmp_path / "fine" / "run" / "ckpt.pt", weights_only=False)
    assert tuned["stats"] == stats.to_json()  # the installed statistics, not new ones
    encoder = {k: v for k, v in tuned["model"].items() if k.startswith("encoder.")}
    decoder = {k: v for k, v in tuned["model"].items() if k.startswith("decoder.")}
    assert all(torch.equal(v, start.state_dict()[k]) for k, v in encoder.items())
    assert any(not torch.equal(v, start.state_dict()[k]) for k, v in decoder.items())

    # Exported, it keeps the installed encoder files byte for byte (the generator's latent space is named by their
    # sha256), even where an export of the same weights would write other bytes: the installed file is given
    # other metadata first, as another torch's exporter would.
    import onnx

    from model_export.ae.export import DECODER_FILE, ENCODER_FILE, export_autoencoder
    from service.inference.models import sha256_of

    installed = onnx.load(str(models / ENCODER_FILE))
    installed.producer_version = "another exporter"
    onnx.save(installed, str(models / ENCODER_FILE))
    encoder_sha, decoder_sha = sha256_of(models / ENCODER_FILE), sha256_of(models / DECODER_FILE)
    entry = export_autoencoder(tmp_path / "fine" / "run" / "ckpt.pt", models, version="0.2.0")
    assert sha256_of(models / ENCODER_FILE) == encoder_sha == entry["files"]["encoder_float"]["sha256"]
    assert entry["files"]["decoder_float"]["sha256"] != decoder_sha  # the decoder is the fine-tune's
    # A folder whose encoder is another network is refused, not silently paired with this decoder.
    other = tmp_path / "other"
    other.mkdir()
    torch.manual_seed(1)
    export_onnx(PatternAutoEncoder(AE_Tiny()).eval(), other)
    with pytest.raises(ValueError, match="not the frozen encoder"):
        export_autoencoder(tmp_path / "fine" / "run" / "ckpt.pt", other)


def test_an_encoder_refit_keeps_the_decoder_files_its_latent_space_and_empty_slot_codes(tmp_path):
    from model_export.ae.export import DECODER_FILE, DECODER_INT8_FILE, ENCODER_FILE, export_autoencoder, installed_autoencoder
    from service.inference.autoencoder import PatternAutoEncoderRuntime, latent_space_of
    from service.inference.models import read_manifest, sha256_of, write_manifest

    models, parent = _export_tiny_trained(tmp_path)
    manifest = read_manifest(models)
    empty = {"codes": [0.5] * int(np.prod(parent["latent_shape"]))}  # as `sewingldm export empty-slot` records it
    manifest["models"][parent["name"]]["empty_slot_latent"] = empty
    write_manifest(manifest, models)
    space = latent_space_of(PatternAutoEncoderRuntime(models))
    start, _ = installed_autoencoder(models)

    (tmp_path / "refit").mkdir()
    config = _tiny_config(tmp_path / "refit", tmp_path / "data", 3)
    config.init_from_models, config.freeze_decoder = str(models), True
    train(config)
    tuned = torch.load(tmp_path / "refit" / "run" / "ckpt.pt", weights_only=False)["model"]
    assert all(torch.equal(v, start.state_dict()[k]) for k, v in tuned.items() if k.startswith("decoder."))
    assert any(not torch.equal(v, start.state_dict()[k]) for k, v in tuned.items() if k.startswith("encoder."))

    decoder_sha, int8_sha, encoder_sha = (sha256_of(models / name) for name in (DECODER_FILE, DECODER_INT8_FILE, ENCODER_FILE))
    entry = export_autoencoder(tmp_path / "refit" / "run" / "ckpt.pt", models, version="0.1.1")
    assert (sha256_of(models / DECODER_FILE), sha256_of(models / DECODER_INT8_FILE)) == (decoder_sha, int8_sha)
    assert entry["files"]["encoder_float"]["sha256"] != encoder_sha  # the refit encoder writes other codes
    # ... in the parent's latent space: a generator trained on the parent's codes pairs with it, and holds empty slots
    # at the parent's codes, which the same decoder reads as empty
    assert entry["latent_space"] == space and latent_space_of(PatternAutoEncoderRuntime(models)) == space
    assert space["autoencoder_version"] == parent["version"] and space["encoder_sha256"] == encoder_sha
    assert entry["empty_slot_latent"] == empty
    assert entry["fine_tuned_from"] == {"version": parent["version"], "kept": ["decoder"], "metrics": parent["metrics"]}

    # A folder whose decoder is another network is refused, not silently paired with this encoder.
    other = tmp_path / "other"
    torch.manual_seed(1)
    export_onnx(PatternAutoEncoder(AE_Tiny()).eval(), other)
    with pytest.raises(ValueError, match="not the frozen decoder"):
        export_autoencoder(tmp_path / "refit" / "run" / "ckpt.pt", other)


def test_a_grown_decoder_decodes_as_before_then_trains_exports_and_loads_with_its_depth(tmp_path):
    from model_export.ae.export import export_autoencoder, installed_autoencoder
    from model_export.ae.model import grow_decoder
    from service.inference.autoencoder import PatternAutoEncoderRuntime

    models, _ = _export_tiny_trained(tmp_path)
    start, _ = installed_autoencoder(models)
    codes = fsq(torch.randn(2, start.cfg.latent_tokens, start.cfg.latent_dim), start.cfg.levels)
    with torch.no_grad():
        before = start.decoder(codes)
        grow_decoder(start, start.cfg.depth + 2)
        torch.testing.assert_close(start.decoder(codes), before, atol=0, rtol=0)  # identity blocks: the same decoding
        grow_decoder(start, head_depth=2)
        torch.testing.assert_close(start.decoder(codes), before, atol=0, rtol=0)  # identity head blocks too
    assert len(start.decoder.blocks) == start.cfg.decoder_blocks == start.cfg.depth + 2
    assert len(start.encoder.blocks) == start.cfg.depth
    assert start.cfg.head_depth == 2 and len(start.decoder.to_edges) == 5  # Linear, GELU, 2 head blocks, Linear
    with pytest.raises(ValueError, match="cannot grow"):
        grow_decoder(start, 1)
    with pytest.raises(ValueError, match="head of 2 blocks cannot grow"):
        grow_decoder(start, head_depth=1)

    (tmp_path / "deep").mkdir()
    config = _tiny_config(tmp_path / "deep", tmp_path / "data", 3, init_from_models=str(models), freeze_encoder=True,
                          grow_decoder_to=AE_Tiny().depth + 2, grow_head_to=1)
    train(config)
    ckpt = tmp_path / "deep" / "run" / "ckpt.pt"
    tuned = torch.load(ckpt, weights_only=False)
    assert tuned["model_config"]["decoder_depth"] == AE_Tiny().depth + 2 and tuned["model_config"]["head_depth"] == 1
    entry = export_autoencoder(ckpt, models, version="0.3.0")
    assert entry["model_config"]["decoder_depth"] == AE_Tiny().depth + 2 and entry["model_config"]["head_depth"] == 1
    reloaded, _ = installed_autoencoder(models)  # the manifest's config builds the grown decoder its weights fit
    assert len(reloaded.decoder.blocks) == AE_Tiny().depth + 2 and reloaded.cfg.head_depth == 1
    runtime = PatternAutoEncoderRuntime(models)
    latent = np.asarray(codes[0].detach(), dtype=np.float64)
    with torch.no_grad():
        expected = reloaded.decoder(codes[:1]).numpy()[0]
    got = runtime.decoder.run(None, {"latent": latent[None].astype(np.float32)})[0][0]
    assert np.abs(got - expected).max() < 0.05 * max(1.0, np.abs(expected).max())  # the int8 file, as served


def test_a_grown_latent_decodes_as_before_keeps_its_base_codes_and_exports_in_its_parents_latent_space(tmp_path):
    from model_export.ae.export import export_autoencoder, installed_autoencoder
    from model_export.ae.model import grow_latent
    from service.inference.autoencoder import PatternAutoEncoderRuntime, latent_space_of
    from service.pattern.representation import encode_pattern

    models, parent = _export_tiny_trained(tmp_path)
    space = latent_space_of(PatternAutoEncoderRuntime(models))
    start, stats = installed_autoencoder(models)
    groups = start.cfg.groups
    spec = parse_specification(make_skirt_document())
    x = torch.from_numpy(standardize(encode_pattern(spec).edge_features, stats).astype(np.float32))[None]
    with torch.no_grad():
        before, codes = start(x)
        grow_latent(start, 2 * groups)
        after, grown_codes = start(x)
    torch.testing.assert_close(after, before, atol=0, rtol=0)  # the new groups are read through zero weights
    by_slot = grown_codes.reshape(1, rep.NUM_SLOTS, 2 * groups, -1)
    torch.testing.assert_close(by_slot[:, :, :groups].reshape(codes.shape), codes, atol=0, rtol=0)  # the base codes
    assert (by_slot[:, :, groups:] != 0).any()  # the new groups are written: their decoder weights get a gradient
    assert (start.cfg.groups, start.cfg.base_groups) == (2 * groups, groups)
    with pytest.raises(ValueError, match="cannot grow"):
        grow_latent(start, groups)

    (tmp_path / "grown").mkdir()
    config = _tiny_config(tmp_path / "grown", tmp_path / "data", 3, init_from_models=str(models), grow_latent_to=2 * groups,
                          freeze_base_codes=True, extra_group_dropout=0.5)
    train(config)
    ckpt = tmp_path / "grown" / "run" / "ckpt.pt"
    tuned = torch.load(ckpt, weights_only=False)
    assert "base_edge_vector_cm" in tuned["history"][-1]  # the base codes alone are validated too
    base_rows = groups * start.cfg.latent_dim
    for name, value in tuned["model"].items():
        if name.startswith("encoder.to_latent."):  # the base codes' rows stay, the new groups' rows train
            assert torch.equal(value[:base_rows], start.state_dict()[name][:base_rows]), name
            assert not torch.equal(value[base_rows:], start.state_dict()[name][base_rows:]), name
        elif name.startswith("encoder."):
            assert torch.equal(value, start.state_dict()[name]), name
    assert any(not torch.equal(v, start.state_dict()[k]) for k, v in tuned["model"].items() if k.startswith("decoder."))

    entry = export_autoencoder(ckpt, models, version="0.4.0")
    assert entry["latent_space"] == space and entry["fine_tuned_from"]["kept"] == ["base codes"]
    assert entry["latent_shape"] == [rep.NUM_SLOTS * 2 * groups, start.cfg.latent_dim]
    runtime = PatternAutoEncoderRuntime(models, reference=True)
    assert latent_space_of(runtime) == space and runtime.latent_shape == (rep.NUM_SLOTS * 2 * groups, start.cfg.latent_dim)
    whole = runtime.encode_latent(spec)
    np.testing.assert_array_equal(whole.reshape(rep.NUM_SLOTS, 2 * groups, -1)[:, :groups].reshape(codes.shape[1:]),
                                  codes[0].numpy())  # the parent's codes, in each slot's first groups

    # A folder whose encoder is another network is refused: its codes are not the base codes this latent grew from.
    other = tmp_path / "other"
    torch.manual_seed(1)
    export_onnx(PatternAutoEncoder(AE_Tiny()).eval(), other)
    with pytest.raises(ValueError, match="not the frozen encoder"):
        export_autoencoder(ckpt, other)


def test_frozen_base_codes_need_a_grown_latent(tmp_path):
    models, _ = _export_tiny_trained(tmp_path)
    (tmp_path / "grown").mkdir()
    with pytest.raises(ValueError, match="grow_latent_to"):
        train(_tiny_config(tmp_path / "grown", tmp_path / "data", 1, init_from_models=str(models), freeze_base_codes=True))


def test_growing_a_decoder_needs_an_installed_one(tmp_path):
    _write_samples(tmp_path / "data", 4)
    with pytest.raises(ValueError, match="init_from_models"):
        train(_tiny_config(tmp_path, tmp_path / "data", 1, grow_decoder_to=3))


def test_training_refuses_to_freeze_both_halves(tmp_path):
    _write_samples(tmp_path / "data", 4)
    config = _tiny_config(tmp_path, tmp_path / "data", 1, freeze_encoder=True, freeze_decoder=True)
    with pytest.raises(ValueError, match="leave nothing to train"):
        train(config)


def test_self_attention_loads_multihead_attention_weights_and_computes_the_same():
    from model_export.ae.model import NUM_SLOTS, SelfAttention

    torch.manual_seed(0)
    reference = torch.nn.MultiheadAttention(32, 4, batch_first=True).eval()
    attention = SelfAttention(32, 4, NUM_SLOTS).eval()
    attention.load_state_dict(reference.state_dict())  # the checkpoints of nn.MultiheadAttention load as they are
    x = torch.randn(3, NUM_SLOTS, 32)
    with torch.no_grad():
        torch.testing.assert_close(attention(x), reference(x, x, x, need_weights=False)[0], atol=1e-6, rtol=1e-5)


def test_the_exported_decoder_has_no_shape_arithmetic(tmp_path):
    import onnx

    model = PatternAutoEncoder(AE_Tiny()).eval()
    _, decoder_path = export_onnx(model, tmp_path)
    ops = [node.op_type for node in onnx.load(str(decoder_path)).graph.node]
    assert "Shape" not in ops and "Gather" not in ops  # reshapes by constant sizes only


def _independent_quadratics(goals: np.ndarray):
    """A batch gradient (B, T, d) -> (grad, loss (B,)) of one quadratic bowl a row, and each row's own gradient."""
    def batch(codes):
        return 2.0 * (codes - goals), ((codes - goals) ** 2).sum(axis=(1, 2))

    def row(b):
        return lambda codes: (2.0 * (codes - goals[b]), float(((codes - goals[b]) ** 2).sum()))

    return batch, row


def test_a_batch_is_searched_as_each_of_its_patterns_alone():
    from service.inference import code_search

    rng = np.random.default_rng(3)
    goals = np.round(rng.uniform(-1, 1, (3, 8, 4)) * 2) / 2
    bounded = rng.uniform(-0.9, 0.9, goals.shape)
    batch, row = _independent_quadratics(goals)
    codes, losses, (kept,) = code_search.search_batch(batch, bounded, 2, 30, keep_at=(10,))
    assert losses.shape == (31, 3)
    for b in range(len(goals)):
        alone, alone_losses, (alone_kept,) = code_search.search_codes(row(b), bounded[b], 2, 30, keep_at=(10,))
        np.testing.assert_array_equal(codes[b], alone)
        np.testing.assert_array_equal(kept[b], alone_kept)
        assert list(losses[:, b]) == alone_losses
    assert (losses.min(axis=0) < losses[0]).all()


def test_the_batched_search_holds_the_codes_of_empty_slots_where_the_encoder_put_them():
    from service.inference import code_search

    rng = np.random.default_rng(4)
    goals = np.round(rng.uniform(-1, 1, (2, 6, 3)) * 2) / 2
    bounded = rng.uniform(-0.9, 0.9, goals.shape)
    held = np.zeros(goals.shape[:2], dtype=bool)
    held[0, :2] = held[1, 4:] = True
    codes, _, _ = code_search.search_batch(_independent_quadratics(goals)[0], bounded, 2, 40, held=held)
    encoder_codes = code_search.quantize(np.arctanh(bounded), 2)
    np.testing.assert_array_equal(codes[held], encoder_codes[held])
    assert not np.array_equal(codes[~held], encoder_codes[~held])  # the free tokens moved


def test_searched_codes_are_written_as_drawn_pairs_with_the_services_loss(tmp_path):
    from model_export.ae.export import installed_autoencoder
    from model_export.ae.gradient import refinement_loss
    from model_export.ae.searched_codes import build_searched_codes
    from model_export.ae.train import load_drawn_pairs
    from service.pattern.representation import NUM_SLOTS

    models, _ = _export_tiny_trained(tmp_path)
    _write_samples(tmp_path / "more", 10)
    out = tmp_path / "searched.npz"
    summary = build_searched_codes([str(tmp_path / "more")], str(out), steps=6, model_dir=str(models), batch_size=3)
    saved = np.load(out)
    assert summary["pairs"] == len(saved["ids"]) > 0 and set(saved["conditions"]) == {"searched"}
    assert (saved["losses"][:, 1] <= saved["losses"][:, 0]).all()

    model, stats = installed_autoencoder(models)
    loss = refinement_loss(model, stats)
    parameters = [p.detach() for p in model.decoder.parameters()]
    levels, groups = model.cfg.levels, model.cfg.groups
    for k in range(len(saved["ids"])):
        target = torch.from_numpy(standardize(saved["features"][k].astype(np.float64), stats).astype(np.float32))[None]
        codes = torch.from_numpy(saved["codes"][k].astype(np.float32) / levels)[None]
        assert abs(float(loss(codes, target, *parameters)[0]) - saved["losses"][k, 1]) < 1e-4  # the service's loss
        with torch.no_grad():
            encoder_codes = torch.round(torch.tanh(model.encoder(target)) * levels)[0].numpy()  # (T, d) levels
        filled = (saved["features"][k][:, rep.EDGE_MASK] > 0).reshape(NUM_SLOTS, -1).any(-1)
        empty = np.repeat(~filled, groups)
        np.testing.assert_array_equal(saved["codes"][k][empty], encoder_codes[empty])

    again = build_searched_codes([str(tmp_path / "more")], str(out), steps=6, model_dir=str(models), batch_size=3)
    assert again["searched"] == 0 and again["pairs"] == summary["pairs"]  # a rerun continues: nothing left to search
    trained, held_out = load_drawn_pairs([str(out)], stats, levels)
    assert len(trained.ids) + len(held_out.ids) == summary["pairs"]
