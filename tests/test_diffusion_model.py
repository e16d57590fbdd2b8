"""The DiT denoiser, the numpy DDIM scheduler, and torch/ONNX sampler parity (tiny configurations)."""

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from model_export.diffusion.model import DiT_Tiny, PatternDiT, count_flops, normalized_residual  # noqa: E402
from service.inference.scheduler import DDIMScheduler, cosine_alphas_cumprod, v_target  # noqa: E402


def randomized(model):
    """A model with every weight random (the zero-initialised output would hide errors)."""
    torch.manual_seed(0)
    with torch.no_grad():
        for p in model.parameters():
            p.normal_(0.0, 0.1)
    return model.eval()


def tiny_model(conditions: bool):
    """A random DiT-Tiny, with the step-2 fusion when `conditions`."""
    model = PatternDiT(DiT_Tiny())
    if conditions:
        model.add_conditions()
    return randomized(model)


def inputs(batch=2, tokens=5, conditions=False):
    g = torch.Generator().manual_seed(1)
    args = [torch.randn(batch, 39, 48, generator=g), torch.tensor([10, 900][:batch]), torch.randn(batch, tokens, 384, generator=g),
            torch.ones(batch, tokens, dtype=torch.bool)]
    if conditions:
        args += [torch.rand(batch, 2, 128, 128, generator=g), torch.ones(batch), torch.randn(batch, 26, generator=g)]
    return args


def test_ddim_recovers_x0_exactly_from_the_true_v():
    abar = cosine_alphas_cumprod()
    scheduler = DDIMScheduler(10)
    assert scheduler.timesteps[0] == 999 and len(scheduler.timesteps) == 10
    rng = np.random.default_rng(0)
    x0, noise = rng.standard_normal((3, 39, 48)), rng.standard_normal((3, 39, 48))
    x = np.sqrt(abar[999]) * x0 + np.sqrt(1 - abar[999]) * noise
    for index, t in enumerate(scheduler.timesteps):
        eps = (x - np.sqrt(abar[t]) * x0) / np.sqrt(1 - abar[t])
        x = scheduler.step(v_target(x0, eps, abar[t]), index, x)
    np.testing.assert_allclose(x, x0, atol=1e-9)


def test_scheduler_rejects_impossible_step_counts():
    with pytest.raises(ValueError):
        DDIMScheduler(0)


def test_a_fresh_model_predicts_zero_and_every_block_starts_as_identity():
    model = PatternDiT(DiT_Tiny()).eval()
    with torch.no_grad():
        assert torch.count_nonzero(model(*inputs())) == 0


def test_padding_the_text_does_not_change_the_prediction():
    model = randomized(PatternDiT(DiT_Tiny()))
    x, t, text, mask = inputs(tokens=5)
    padded = torch.cat([text, torch.randn(2, 3, 384)], dim=1)
    padded_mask = torch.cat([mask, torch.zeros(2, 3, dtype=torch.bool)], dim=1)
    with torch.no_grad():
        torch.testing.assert_close(model(x, t, text, mask), model(x, t, padded, padded_mask), atol=1e-5, rtol=1e-5)


def test_the_fused_residual_has_the_latent_features_statistics():
    f_bs, f_z = torch.randn(2, 39, 16) * 5 + 3, torch.randn(2, 39, 16) * 0.5 - 1
    residual = normalized_residual(f_bs, f_z) - f_z
    torch.testing.assert_close(residual.mean(dim=(1, 2)), f_z.mean(dim=(1, 2)), atol=1e-4, rtol=1e-4)
    torch.testing.assert_close(residual.std(dim=(1, 2)), f_z.std(dim=(1, 2)), atol=1e-4, rtol=1e-4)


def test_step_two_trains_only_the_new_modules_and_the_attention_output_layers():
    model = PatternDiT(DiT_Tiny())
    model.add_conditions()
    trained = {id(p) for p in model.step2_parameters()}
    names = [n for n, p in model.named_parameters() if id(p) in trained]
    assert all(n.startswith("fusion.") or n.endswith(("attn.proj.weight", "attn.proj.bias")) for n in names)
    in_blocks = [n for n in names if n.startswith("blocks.")]
    assert sum(n.split(".")[2] == "attn" for n in in_blocks) == 2 * len(model.blocks)  # weight and bias per block
    assert sum(n.split(".")[2] == "cross_attn" for n in in_blocks) == 2 * len(model.blocks)
    with torch.no_grad():
        out = model.eval()(*inputs(conditions=True))
    assert out.shape == (2, 39, 48)


def test_the_conditions_add_to_the_context_flops_not_to_each_step():
    cfg = DiT_Tiny()
    text_only = count_flops(cfg)
    cfg.with_conditions = True
    with_conditions = count_flops(cfg)
    assert with_conditions["context"] > text_only["context"] > 0
    assert with_conditions["step"] == text_only["step"] > 0


def test_the_sketch_cnns_conv_blocks_keep_its_tokens_and_add_only_to_the_context():
    from model_export.diffusion.model import SketchEmbedder

    plain, blocked = SketchEmbedder(32, 4), SketchEmbedder(32, 4, blocks=2)
    sketch = torch.rand(3, 2, 128, 128)
    with torch.no_grad():
        assert plain(sketch).shape == blocked(sketch).shape == (3, 128, 32)  # 2 views x 8 x 8 tokens
    # Without blocks the CNN's parameter names are those of the exports before the option (cnn.0, cnn.2, cnn.4).
    assert {name.split(".")[1] for name in plain.state_dict() if name.startswith("cnn.")} == {"0", "2", "4"}
    cfg = DiT_Tiny()
    cfg.with_conditions = True
    base = count_flops(cfg)
    cfg.sketch_blocks = 1
    assert count_flops(cfg)["context"] > base["context"] and count_flops(cfg)["step"] == base["step"]
    model = PatternDiT(cfg)
    with torch.no_grad():
        assert model.eval()(*inputs(conditions=True)).shape == (2, 39, 48)


@pytest.mark.parametrize("conditions", [False, True])
def test_torch_and_onnx_sample_the_same_latent(tmp_path, conditions):
    pytest.importorskip("onnx")
    from model_export.diffusion.export import export_split_denoiser, sampler_parity

    model = tiny_model(conditions)
    names = export_split_denoiser(model, tmp_path)
    assert sampler_parity(model, tmp_path, names, steps=6) < 1e-3


@pytest.mark.parametrize("conditions", [False, True])
def test_the_split_graphs_compute_what_the_whole_graph_did(tmp_path, conditions):
    onnx = pytest.importorskip("onnx")
    from model_export.diffusion.export import CONTEXT_FILE, DENOISER_FILE, export_denoiser, sampling_gap
    from model_export.diffusion.split import split_denoiser
    from service.inference.pipeline import DenoiserSessions

    model = tiny_model(conditions)
    export_denoiser(model, tmp_path / "whole.onnx")
    io = split_denoiser(tmp_path / "whole.onnx", tmp_path / CONTEXT_FILE, tmp_path / DENOISER_FILE)
    assert io["step_inputs"][:2] == ["latent", "timestep"] and io["step_outputs"] == ["v"]
    assert not {"latent", "timestep"} & set(io["context_inputs"])
    step_ops = {node.op_type for node in onnx.load(str(tmp_path / DENOISER_FILE)).graph.node}
    assert "Conv" not in step_ops  # the sketch CNN runs once per request, in the context graph
    assert not {"text_features", "sketch", "body"} & set(io["step_inputs"])  # every condition is read through the context
    whole = DenoiserSessions(tmp_path / "whole.onnx")
    split = DenoiserSessions(tmp_path / DENOISER_FILE, tmp_path / CONTEXT_FILE)
    assert split.token_shape == whole.token_shape == (39, 48)
    assert sampling_gap(whole, split, conditions, whole.token_shape, steps=4) < 1e-6


def test_a_graph_whose_output_ignores_the_latent_is_not_split(tmp_path):
    onnx = pytest.importorskip("onnx")
    from onnx import TensorProto, helper

    from model_export.diffusion.split import split_denoiser

    graph = helper.make_graph(
        [helper.make_node("Identity", ["text_features"], ["v"])], "no_step",
        [helper.make_tensor_value_info(name, TensorProto.FLOAT, [1, 3]) for name in ("latent", "timestep", "text_features")],
        [helper.make_tensor_value_info("v", TensorProto.FLOAT, [1, 3])])
    onnx.save(helper.make_model(graph), str(tmp_path / "whole.onnx"))
    with pytest.raises(ValueError, match="does not depend on"):
        split_denoiser(tmp_path / "whole.onnx", tmp_path / "c.onnx", tmp_path / "s.onnx")


def test_the_slot_tokens_are_as_wide_as_the_autoencoder_makes_them():
    cfg = DiT_Tiny()
    cfg.slot_values = 96  # an auto-encoder with 16 groups of 6 values per slot
    model = randomized(PatternDiT(cfg))
    x, t, text, mask = inputs()
    with torch.no_grad():
        out = model(torch.randn(2, 39, 96), t, text, mask)
    assert out.shape == (2, 39, 96)
    assert count_flops(cfg)["step"] > count_flops(DiT_Tiny())["step"]


def test_an_installed_whole_graph_is_split_in_place_once(tmp_path):
    pytest.importorskip("onnx")
    from model_export.diffusion.export import DENOISER_FILE, export_denoiser, split_installed
    from service.inference.models import model_entry, set_model_entry, sha256_of
    from service.inference.pipeline import DIFFUSION

    model = randomized(PatternDiT(DiT_Tiny()))
    export_denoiser(model, tmp_path / DENOISER_FILE)
    set_model_entry(DIFFUSION, {"name": DIFFUSION, "version": "1.0.0", "model_config": model.cfg.to_dict(), "flops_per_call": 1,
                                "files": {"denoiser": {"path": DENOISER_FILE, "sha256": sha256_of(tmp_path / DENOISER_FILE)}}}, tmp_path)
    entry = split_installed(tmp_path, "1.0.1")
    assert entry["version"] == "1.0.1" and entry["split_parity_max_abs"] < 1e-6
    assert set(entry["files"]) == {"context", "denoiser"} and "flops_per_call" not in entry
    assert model_entry(DIFFUSION, tmp_path) == entry  # written, and every file matches its sha256
    with pytest.raises(ValueError, match="split already"):
        split_installed(tmp_path)


@pytest.mark.parametrize("conditions", [False, True])
def test_a_lost_checkpoint_is_rebuilt_exactly_from_the_installed_export(tmp_path, conditions):
    pytest.importorskip("onnx")
    from model_export.diffusion.export import export_split_denoiser, split_files
    from model_export.diffusion.recover import recover_checkpoint
    from service.inference.models import set_model_entry
    from service.inference.pipeline import DIFFUSION

    model = tiny_model(conditions)
    export_split_denoiser(model, tmp_path)
    set_model_entry(DIFFUSION, {"name": DIFFUSION, "version": "1.0.0", "model_config": model.cfg.to_dict(), "latent_scale": 0.9,
                                "files": split_files(tmp_path)}, tmp_path)
    info = recover_checkpoint(tmp_path, tmp_path / "ckpt.pt")
    assert info["recovered_from"]["sampler_gap"] < 1e-5 and info["latent_scale"] == 0.9
    rebuilt = torch.load(tmp_path / "ckpt.pt", weights_only=False)["model"]
    original = model.state_dict()
    assert rebuilt.keys() == original.keys()
    for name, value in original.items():  # every weight, bit for bit: none was left at its random fill
        assert torch.equal(rebuilt[name], value), name


def test_a_rebuilt_checkpoint_of_another_model_is_refused(tmp_path):
    pytest.importorskip("onnx")
    from model_export.diffusion.export import export_split_denoiser, split_files
    from model_export.diffusion.recover import RecoveryError, recover_model
    from service.inference.models import set_model_entry
    from service.inference.pipeline import DIFFUSION

    model = randomized(PatternDiT(DiT_Tiny()))
    export_split_denoiser(model, tmp_path)
    config = {**model.cfg.to_dict(), "width": 64}  # a manifest that names another architecture than its files hold
    set_model_entry(DIFFUSION, {"name": DIFFUSION, "version": "1.0.0", "model_config": config, "latent_scale": 1.0,
                                "files": split_files(tmp_path)}, tmp_path)
    with pytest.raises(RecoveryError):
        recover_model(tmp_path)
