"""Installing models from a candidate folder (`scripts/candidate_models.sh`, an export's `--model-dir`) into the
served one: `sewingldm install NAME [NAME ...] --from DIR`.

The models are checked first and together, and nothing is written when a check fails:
- every file of each named entry matches its sha256 in DIR's manifest (`model_entry`);
- the generator and the auto-encoder that will be installed side by side share a latent space (`entry_latent_space`):
  a generator reads no other auto-encoder's codes, so a new latent space installs both together;
- no file would overwrite one that another installed model still names.
Files are copied under a temporary name and then renamed over the old ones, the manifest is written last, and the
files that only the replaced entries named are removed.
"""

from __future__ import annotations

import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path

from .models import MODEL_DIR, ModelUnavailable, model_entry, read_manifest, sha256_of, write_manifest


class InstallError(ValueError):
    """An install that would leave the served models inconsistent; nothing was written."""


@dataclass
class Installed:
    """What one install did, per model: (version before or None, version now), and the files it touched."""

    versions: dict[str, tuple[str | None, str]] = field(default_factory=dict)
    copied: list[str] = field(default_factory=list)
    unchanged: list[str] = field(default_factory=list)
    removed: list[str] = field(default_factory=list)


def _check_latent_spaces(models: dict[str, dict]) -> None:
    """`models`: the manifest's entries as they would be after the install."""
    from .autoencoder import AUTOENCODER, reads_latent_space
    from .pipeline import DIFFUSION

    generator, autoencoder = models.get(DIFFUSION), models.get(AUTOENCODER)
    if generator is None or autoencoder is None or "latent_space" not in generator:
        return
    space = generator["latent_space"]
    if not reads_latent_space(space, autoencoder):
        raise InstallError(f"{DIFFUSION} {generator['version']} was trained on the codes of {AUTOENCODER} "
                           f"{space['autoencoder_version']}, and {AUTOENCODER} {autoencoder['version']} writes other "
                           "codes: install the generator trained on its latent with it")


def install_models(names: list[str], source: str | Path, model_dir: str | Path = MODEL_DIR) -> Installed:
    """Install the entries `names` of `source`'s manifest, with their files, into `model_dir`."""
    source, model_dir = Path(source), Path(model_dir)
    if not names:
        raise InstallError("name at least one model to install")
    if source.resolve() == model_dir.resolve():
        raise InstallError(f"{source} is the folder the models are installed in")
    try:
        entries = {name: model_entry(name, source) for name in dict.fromkeys(names)}
    except ModelUnavailable as error:
        raise InstallError(str(error)) from None
    manifest = read_manifest(model_dir)
    installed = manifest.setdefault("models", {})
    after = {**installed, **entries}
    _check_latent_spaces(after)

    kept_paths = {item["path"]: (other, item["sha256"]) for other, entry in installed.items() if other not in entries
                  for item in entry["files"].values()}
    for name, entry in entries.items():
        for item in entry["files"].values():
            holder = kept_paths.get(item["path"])
            if holder is not None and holder[1] != item["sha256"]:
                raise InstallError(f"{name}'s file {item['path']} would overwrite the {holder[0]} file of that name")

    report = Installed(versions={name: (installed.get(name, {}).get("version"), entry["version"])
                                 for name, entry in entries.items()})
    staged = []  # (temporary path, final path)
    try:
        for entry in entries.values():
            for item in entry["files"].values():
                target = model_dir / item["path"]
                if target.exists() and sha256_of(target) == item["sha256"]:
                    report.unchanged.append(item["path"])
                    continue
                temporary = target.with_name(target.name + ".installing")
                shutil.copyfile(source / item["path"], temporary)
                staged.append((temporary, target))
                report.copied.append(item["path"])
    except OSError:
        for temporary, _ in staged:
            temporary.unlink(missing_ok=True)
        raise
    for temporary, target in staged:
        os.replace(temporary, target)

    named_after = {item["path"] for entry in after.values() for item in entry["files"].values()}
    named_before = {item["path"] for name in entries if name in installed for item in installed[name]["files"].values()}
    manifest["models"] = after
    write_manifest(manifest, model_dir)
    for path in sorted(named_before - named_after):
        (model_dir / path).unlink(missing_ok=True)
        report.removed.append(path)
    return report
