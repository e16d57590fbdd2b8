"""Every committed training config loads into its trainer's config class: a renamed or removed field, or a typo in
a config nobody has run since, fails here instead of at the start of a long run."""

from pathlib import Path

import pytest

CONFIG_DIR = Path(__file__).resolve().parents[1] / "model_export" / "configs"


def trainer_config_class(path: Path):
    """The config class of the trainer a file is for, by its name (`sewingldm train {ae,reader,fusion,diffusion}`)."""
    name = path.stem
    if name.startswith("ae"):
        from model_export.ae.train import TrainConfig
    elif name.startswith(("reader", "slot_reader")):
        from model_export.reader.train import TrainConfig
    elif name.startswith("fusion_pretrain"):
        from model_export.diffusion.pretrain_fusion import FusionPretrainConfig as TrainConfig
    elif name.startswith("diffusion"):
        from model_export.diffusion.train import TrainConfig
    else:
        raise AssertionError(f"{path.name}: no trainer is known for this config's name")
    return TrainConfig


CONFIG_FILES = sorted(CONFIG_DIR.glob("*.yaml"))


def test_configs_are_found():
    assert len(CONFIG_FILES) >= 10, CONFIG_FILES


@pytest.mark.parametrize("path", CONFIG_FILES, ids=lambda p: p.name)
def test_config_loads(path):
    cfg = trainer_config_class(path).from_file(path)
    assert cfg.out_dir.startswith("runs/"), f"{path.name}: a run writes under runs/, which git ignores"
    if path.stem.startswith("ae"):
        cfg.model_config()  # the named model and its overrides exist
        assert not (cfg.freeze_encoder and cfg.freeze_decoder)
