"""Every committed training config loads into its trainer's config class: a renamed or removed field, or a typo in
a config nobody has run since, fails here instead of at the start of a long run."""

from pathlib import Path

import pytest

from model_export.commands import trainer

CONFIG_DIR = Path(__file__).resolve().parents[1] / "model_export" / "configs"


def trainer_model(path: Path) -> str:
    """The `sewingldm train MODEL` a config file is for, by its name."""
    name = path.stem
    for prefix, model in (("ae", "ae"), ("reader", "reader"), ("slot_reader", "reader"), ("fusion_pretrain", "fusion"),
                          ("diffusion", "diffusion")):
        if name.startswith(prefix):
            return model
    raise AssertionError(f"{path.name}: no trainer is known for this config's name")


CONFIG_FILES = sorted(CONFIG_DIR.glob("*.yaml"))


def test_configs_are_found():
    assert len(CONFIG_FILES) >= 10, CONFIG_FILES


@pytest.mark.parametrize("path", CONFIG_FILES, ids=lambda p: p.name)
def test_config_loads(path):
    config_class, _ = trainer(trainer_model(path))
    cfg = config_class.from_file(path)
    assert cfg.out_dir.startswith("runs/"), f"{path.name}: a run writes under runs/, which git ignores"
    if trainer_model(path) == "ae":
        cfg.model_config()  # the named model and its overrides exist
        assert not (cfg.freeze_encoder and cfg.freeze_decoder)
