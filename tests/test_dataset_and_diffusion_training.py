"""The conditioned training set (`sewingldm dataset build`) and the two diffusion training steps, tiny."""

import shutil

import numpy as np
import pytest

from conftest import GARMENTCODEDATA, needs_shared_data

torch = pytest.importorskip("torch")

from model_export.dataset import build_dataset, load_dataset  # noqa: E402


@pytest.fixture(scope="module")
def small_source(tmp_path_factory):
    """Eight real samples in their own layout (copied into a temporary folder, never into the project)."""
    if not GARMENTCODEDATA.is_dir():
        pytest.skip("the real GarmentCodeData samples (../shared/data/garmentcodedata) are not on this machine")
    root = tmp_path_factory.mktemp("src")
    for folder in sorted(p for p in GARMENTCODEDATA.iterdir() if p.is_dir())[:8]:
        shutil.copytree(folder, root / folder.name)
    return root


@pytest.fixture(scope="module")
def built(small_source, tmp_path_factory):
    out = tmp_path_factory.mktemp("dataset")
    build_dataset(small_source, out, seed=0)
    return out


@needs_shared_data
def test_the_built_set_holds_every_condition_of_every_sample(built):
    data = load_dataset(built)
    n = len(data["index"]["ids"])
    assert n == 8 and data["edge_features"].shape == (n, 39 * 37, 29)
    assert data["sketches"].shape == (n, 2, 2, 128, 128) and data["sketches"].dtype == np.uint8
    assert data["body"].shape == (n, 26) and np.isfinite(data["body"]).all()
    assert all(len(c) == 8 and all(isinstance(t, str) and t for t in c) for c in data["captions"])
    assert (data["sketches"].reshape(n * 4, -1).max(axis=1) > 0).all()  # every drawing has strokes


@needs_shared_data
def test_the_build_is_deterministic(small_source, built, tmp_path):
    build_dataset(small_source, tmp_path, seed=0)
    a, b = load_dataset(built), load_dataset(tmp_path)
    np.testing.assert_array_equal(a["sketches"], b["sketches"])
    np.testing.assert_array_equal(a["edge_features"], b["edge_features"])
    assert a["captions"] == b["captions"]


@needs_shared_data
def test_both_training_steps_run_resume_and_export_a_sampler_that_matches_torch(built, tmp_path):
    from model_export.diffusion.export import export_diffusion
    from model_export.diffusion.train import TrainConfig, build_model, train
    from service.inference.models import read_manifest

    common = dict(dataset_dir=str(built), model="DiT-Tiny", batch_size=4, warmup_steps=2, eval_interval=3, threads=1)
    step1 = TrainConfig(out_dir=str(tmp_path / "text"), step=1, max_steps=4, **common)
    first = train(step1)
    assert first["step"] == 4 and np.isfinite(first["history"]["val_loss"]).all()
    step1.max_steps = 6
    assert train(step1)["step"] == 6  # resumed from its checkpoint, not restarted

    step2 = TrainConfig(out_dir=str(tmp_path / "cond"), step=2, init_from=str(tmp_path / "text" / "ckpt.pt"), max_steps=3, **common)
    result = train(step2)
    ckpt = torch.load(result["checkpoint"], weights_only=False)
    before = torch.load(tmp_path / "text" / "ckpt.pt", weights_only=False)["model"]
    frozen = [k for k in before if k.startswith("blocks.0.mlp")]
    assert all(torch.equal(before[k], ckpt["model"][k]) for k in frozen)  # step 2 leaves the MLPs alone

    # The checkpoint names the latent space it learned (the installed float encoder), the export carries it on.
    installed = read_manifest()["models"]["pattern-autoencoder"]["files"]["encoder_float"]["sha256"]
    assert ckpt["latent_space"]["encoder_sha256"] == installed and ckpt["model_config"]["slot_values"] == 48
    with pytest.raises(ValueError, match="takes slot tokens of 48 values"):
        build_model(step2, slot_values=96)  # step 2 on another auto-encoder's latent: refused

    model_dir = tmp_path / "models"
    shutil.copytree("service/models", model_dir)
    entry = export_diffusion(result["checkpoint"], model_dir)
    assert entry["conditions"] == ["text", "sketch", "body"] and entry["parity_max_abs"] < 1e-3
    assert entry["latent_space"] == ckpt["latent_space"]

    # A lost step-2 checkpoint is rebuilt from its export, and step 2 continues from it: the fusion it learned is
    # kept (not made anew), the frozen layers stay frozen.
    from model_export.diffusion.recover import recover_checkpoint

    recover_checkpoint(model_dir, tmp_path / "recovered.pt")
    recovered = torch.load(tmp_path / "recovered.pt", weights_only=False)["model"]
    assert all(torch.equal(recovered[k], ckpt["model"][k]) for k in ckpt["model"])
    more = TrainConfig(out_dir=str(tmp_path / "more"), step=2, init_from=str(tmp_path / "recovered.pt"), max_steps=2, **common)
    model, _, _ = build_model(more, slot_values=48)
    assert all(torch.equal(model.state_dict()[k], recovered[k]) for k in recovered)
    continued = torch.load(train(more)["checkpoint"], weights_only=False)["model"]
    assert all(torch.equal(recovered[k], continued[k]) for k in frozen)
    assert not torch.equal(recovered["fusion.queries"], continued["fusion.queries"])

    # Both steps again from the rebuilt model: step 1 continues its DiT without the fusion, step 2 then takes
    # the fusion it had learned rather than a new one.
    again1 = TrainConfig(out_dir=str(tmp_path / "text_more"), step=1, init_from=str(tmp_path / "recovered.pt"), max_steps=2, **common)
    model, scale, _ = build_model(again1, slot_values=48)
    assert model.fusion is None and scale == torch.load(tmp_path / "recovered.pt", weights_only=False)["latent_scale"]
    assert all(torch.equal(model.state_dict()[k], recovered[k]) for k in model.state_dict())
    train(again1)
    again2 = TrainConfig(out_dir=str(tmp_path / "cond_more"), step=2, init_from=str(tmp_path / "text_more" / "ckpt.pt"),
                         fusion_from=str(tmp_path / "recovered.pt"), max_steps=2, **common)
    model, _, _ = build_model(again2, slot_values=48)
    assert all(torch.equal(model.state_dict()[k], recovered[k]) for k in recovered if k.startswith("fusion."))
    with pytest.raises(ValueError, match="holds no sketch-body fusion"):
        build_model(TrainConfig(**{**again2.__dict__, "fusion_from": str(tmp_path / "text_more" / "ckpt.pt")}), slot_values=48)


@needs_shared_data
def test_step_two_with_the_residual_projection_starts_as_step_one_and_learns_its_residual(built, tmp_path):
    from model_export.diffusion.export import export_diffusion
    from model_export.diffusion.recover import recover_checkpoint
    from model_export.diffusion.train import Batches, TrainConfig, build_model, train

    common = dict(dataset_dir=str(built), model="DiT-Tiny", batch_size=4, warmup_steps=2, eval_interval=2, threads=1)
    train(TrainConfig(out_dir=str(tmp_path / "text"), step=1, max_steps=4, **common))
    step1_model, scale, _ = build_model(TrainConfig(step=1, init_from=str(tmp_path / "text" / "ckpt.pt"), **common), slot_values=48)
    step2 = TrainConfig(out_dir=str(tmp_path / "cond"), step=2, init_from=str(tmp_path / "text" / "ckpt.pt"), max_steps=4,
                        model_overrides={"residual_projection": True}, sketch_latent_weight=0.5, **common)
    model, _, _ = build_model(step2, slot_values=48)
    assert model.cfg.residual_projection and not torch.any(model.fusion.residual.weight)

    # At its start, step 2 is step 1's function: the residual is zero whatever the sketch and body.
    from model_export.diffusion.data import prepare_diffusion_data

    data = prepare_diffusion_data(built)
    batches = Batches(data, np.arange(len(data.latents)), step2, scale, seed=0)
    rows = np.arange(min(4, len(data.latents)))
    x_t, t, _ = batches.noised(rows, np.random.default_rng(0))
    conditions = batches.conditions(rows, np.random.default_rng(1), drop=False)
    text_only = {k: conditions[k] for k in ("text", "text_mask")}
    with torch.no_grad():
        assert torch.equal(model.eval()(x_t, t, **conditions), step1_model.eval()(x_t, t, **text_only))

    step2.max_steps = 2
    train(step2)
    head = torch.load(tmp_path / "cond" / "ckpt.pt", weights_only=False)["sketch_latent_head"]  # the auxiliary head
    step2.max_steps = 4
    result = train(step2)  # resumed, its head with it
    ckpt = torch.load(result["checkpoint"], weights_only=False)
    assert result["step"] == 4 and not torch.equal(head["weight"], ckpt["sketch_latent_head"]["weight"])
    assert not any(k.startswith("sketch_latent") or "latent_head" in k for k in ckpt["model"])  # not part of the model
    assert torch.any(ckpt["model"]["fusion.residual.weight"] != 0)  # the residual is learned
    later = TrainConfig(**{**step2.__dict__, "out_dir": str(tmp_path / "cond_later"), "init_from": result["checkpoint"], "max_steps": 1})
    train(later)  # a step 2 continued from this one's checkpoint starts from its head too (one step away from it)
    moved = torch.load(tmp_path / "cond_later" / "ckpt.pt", weights_only=False)["sketch_latent_head"]["weight"]
    assert (moved - ckpt["sketch_latent_head"]["weight"]).abs().max() < 1e-2
    assert [at for at, _ in result["history"]["val_loss_no_sketch"]] == [2, 4]  # the sketch's gain, at each validation
    assert [at for at, _ in result["history"]["train_sketch_latent"]] == [2, 4]  # the head's loss, apart from the v-MSE
    model_dir = tmp_path / "models"
    shutil.copytree("service/models", model_dir)
    entry = export_diffusion(result["checkpoint"], model_dir)
    assert entry["model_config"]["residual_projection"] is True and entry["parity_max_abs"] < 1e-3
    recover_checkpoint(model_dir, tmp_path / "recovered.pt")  # rebuilt from the export, the projection with it
    recovered = torch.load(tmp_path / "recovered.pt", weights_only=False)["model"]
    assert all(torch.equal(recovered[k], ckpt["model"][k]) for k in ckpt["model"])

    with pytest.raises(ValueError, match="step 2 keeps its step-1 model"):
        build_model(TrainConfig(**{**step2.__dict__, "model_overrides": {"width": 64}}), slot_values=48)
    # A fusion learned without the projection is taken, the projection then starts at zero.
    plain = TrainConfig(out_dir=str(tmp_path / "plain"), step=2, init_from=str(tmp_path / "text" / "ckpt.pt"), max_steps=2, **common)
    train(plain)
    taken, _, _ = build_model(TrainConfig(**{**step2.__dict__, "fusion_from": str(tmp_path / "plain" / "ckpt.pt")}), slot_values=48)
    donor = torch.load(tmp_path / "plain" / "ckpt.pt", weights_only=False)["model"]
    assert torch.equal(taken.state_dict()["fusion.queries"], donor["fusion.queries"]) and not torch.any(taken.fusion.residual.weight)


def test_the_sketch_latent_loss_recovers_the_clean_latent_and_counts_only_samples_with_a_sketch():
    from model_export.diffusion.train import sketch_latent_loss
    from service.inference.scheduler import cosine_alphas_cumprod

    abar = torch.from_numpy(cosine_alphas_cumprod()).float()
    generator = torch.Generator().manual_seed(0)
    x0, noise = torch.randn(3, 39, 48, generator=generator), torch.randn(3, 39, 48, generator=generator)
    t = torch.tensor([0, 500, 990])
    a, s = abar[t].sqrt()[:, None, None], (1 - abar[t]).sqrt()[:, None, None]
    x_t, v = a * x0 + s * noise, a * noise - s * x0
    assert sketch_latent_loss(x0, x_t, t, v, torch.ones(3), abar) < 1e-10
    off = x0 + torch.tensor([1.0, 2.0, 3.0])[:, None, None]  # errors of 1, 2 and 3 per value
    assert sketch_latent_loss(off, x_t, t, v, torch.tensor([1.0, 0.0, 1.0]), abar) == pytest.approx(5.0, rel=1e-4)  # (1 + 9) / 2
    assert sketch_latent_loss(off, x_t, t, v, torch.zeros(3), abar) == 0.0  # no sketch in the batch: no loss


@needs_shared_data
def test_the_fusion_pretrained_on_sketch_to_latent_resumes_and_seeds_step_two_with_its_head(built, tmp_path):
    from model_export.diffusion.pretrain_fusion import FusionPretrainConfig, pretrain_fusion
    from model_export.diffusion.train import TrainConfig, build_model, train

    common = dict(dataset_dir=str(built), model="DiT-Tiny", batch_size=4, warmup_steps=2, eval_interval=2, threads=1)
    train(TrainConfig(out_dir=str(tmp_path / "text"), step=1, max_steps=2, **common))
    step1_ckpt = str(tmp_path / "text" / "ckpt.pt")
    pre = FusionPretrainConfig(dataset_dir=str(built), out_dir=str(tmp_path / "pre"), init_from=step1_ckpt, batch_size=4,
                               learning_rate=3e-3, warmup_steps=1, max_steps=2, eval_interval=2, threads=1,
                               model_overrides={"fusion_depth": 2, "sketch_blocks": 1})
    first = pretrain_fusion(pre)
    pre.max_steps = 12
    result = pretrain_fusion(pre)  # resumed at step 2
    history = result["history"]
    assert result["step"] == 12 and history["step"] == list(range(2, 13, 2))
    assert history["val_loss"][-1] < history["val_loss"][0]  # it learns the (tiny) set's latents
    assert history["slot_mean_mse"] > 0 and first["history"]["step"] == [2]
    pretrained = torch.load(result["checkpoint"], weights_only=False)
    assert all(k.startswith("fusion.") for k in pretrained["model"]) and "sketch_latent_head" in pretrained

    # Step 2 takes the fusion and the head; its residual projection starts at zero.
    step2 = TrainConfig(out_dir=str(tmp_path / "cond"), step=2, init_from=step1_ckpt, fusion_from=result["checkpoint"],
                        max_steps=1, sketch_latent_weight=0.5,
                        model_overrides={"fusion_depth": 2, "sketch_blocks": 1, "residual_projection": True},
                        **{**common, "warmup_steps": 1})
    model, _, _ = build_model(step2, slot_values=48)
    assert all(torch.equal(model.state_dict()[k], v) for k, v in pretrained["model"].items())
    assert not torch.any(model.fusion.residual.weight)
    train(step2)
    head = torch.load(tmp_path / "cond" / "ckpt.pt", weights_only=False)["sketch_latent_head"]["weight"]
    assert (head - pretrained["sketch_latent_head"]["weight"]).abs().max() < 1e-2  # one step from the pretrained head
    with pytest.raises(ValueError, match="shaped otherwise"):  # the fusion options must be the pretrained ones
        build_model(TrainConfig(**{**step2.__dict__, "model_overrides": {"residual_projection": True}}), slot_values=48)
    with pytest.raises(ValueError, match="sketch_blocks"):  # the sketch CNN's conv blocks are part of its shape
        build_model(TrainConfig(**{**step2.__dict__, "model_overrides": {"fusion_depth": 2, "residual_projection": True}}), slot_values=48)
    with pytest.raises(ValueError, match="takes only"):
        pretrain_fusion(FusionPretrainConfig(**{**pre.__dict__, "model_overrides": {"width": 64}}))


@needs_shared_data
def test_drawn_codes_pair_the_installed_generators_draws_of_training_samples_with_their_patterns_and_resume(tmp_path):
    from model_export.data import is_validation_id
    from model_export.diffusion.drawn_codes import build_drawn_codes
    from service.inference.autoencoder import PatternAutoEncoderRuntime

    out = tmp_path / "drawn.npz"
    summary = build_drawn_codes(str(GARMENTCODEDATA), str(out), ("text", "body"), limit=3)
    assert summary["drawn"] == 3 and summary["pairs"] + summary["other_panel_set"] + summary["skipped"] == 3
    pairs = np.load(out)
    autoencoder = PatternAutoEncoderRuntime()
    assert pairs["codes"].shape[1:] == autoencoder.latent_shape and pairs["codes"].dtype == np.int8
    assert np.abs(pairs["codes"]).max() <= autoencoder.levels
    assert len(pairs["visited"]) == 3 and not any(is_validation_id(str(i)) for i in pairs["visited"])  # training split only
    assert pairs["features"].shape[0] == len(pairs["ids"]) == summary["pairs"]
    again = build_drawn_codes(str(GARMENTCODEDATA), str(out), ("text", "body"), limit=3)  # a rerun continues: nothing new
    assert again["drawn"] == 0 and again["pairs"] == summary["pairs"]
