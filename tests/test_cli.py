import json
import subprocess
import sys

from conftest import needs_shared_data, GARMENTCODEDATA, make_skirt_document
from service.cli import main
from service.pattern.spec import load_specification
from service.pattern.validation import validate_specification


def _write(tmp_path, name, document):
    path = tmp_path / f"{name}_specification.json"
    path.write_text(json.dumps(document))
    return path


def test_validate_exits_1_with_the_messages_when_invalid(tmp_path, capsys):
    good = _write(tmp_path, "good", make_skirt_document())
    broken = make_skirt_document()
    broken["pattern"]["stitches"][0][0]["panel"] = "nowhere"
    bad = _write(tmp_path, "bad", broken)
    assert main(["validate", str(good)]) == 0
    assert main(["validate", str(good), str(bad)]) == 1
    out = capsys.readouterr().out
    assert "no panel named 'nowhere'" in out and "1 invalid" in out


def test_roundtrip_writes_each_pattern_and_a_summary_line(tmp_path, capsys):
    source = tmp_path / "in" / "sample_a"
    source.mkdir(parents=True)
    _write(source, "sample_a", make_skirt_document())
    assert main(["roundtrip", str(tmp_path / "in"), "--out", str(tmp_path / "out")]) == 0
    assert "1 patterns, 1 exact" in capsys.readouterr().out
    decoded = load_specification(tmp_path / "out" / "sample_a_specification.json")
    assert validate_specification(decoded) == []


def test_render_writes_svg_and_png(tmp_path):
    source = _write(tmp_path, "s", make_skirt_document())
    assert main(["render", str(source), "--out", str(tmp_path / "s.svg")]) == 0
    assert main(["render", str(source), "--out", str(tmp_path / "s.png"), "--view", "front"]) == 0
    assert (tmp_path / "s.svg").read_text().startswith("<svg")
    assert (tmp_path / "s.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_console_script_is_installed():
    result = subprocess.run([sys.executable, "-m", "service.cli", "--help"], capture_output=True, text=True)
    assert result.returncode == 0 and "roundtrip" in result.stdout


@needs_shared_data
def test_roundtrip_of_real_samples_is_exact(tmp_path, capsys):
    subset = tmp_path / "subset"
    for folder in sorted(GARMENTCODEDATA.iterdir())[:40]:
        (subset / folder.name).mkdir(parents=True)
        spec_file = folder / f"{folder.name}_specification.json"
        (subset / folder.name / spec_file.name).write_bytes(spec_file.read_bytes())
    assert main(["roundtrip", str(subset), "--out", str(tmp_path / "out")]) == 0
    assert "40 patterns, 40 exact" in capsys.readouterr().out


def _model_folder(root, entries):
    """A model folder whose manifest holds `entries` {name: {version, files {role: (path, bytes)}, extra keys}}."""
    from service.inference.models import sha256_of, write_manifest

    root.mkdir(parents=True, exist_ok=True)
    models = {}
    for name, spec in entries.items():
        files = {}
        for role, (path, data) in spec["files"].items():
            (root / path).write_bytes(data)
            files[role] = {"path": path, "sha256": sha256_of(root / path)}
        models[name] = {"name": name, "version": spec["version"], "files": files,
                        **{k: v for k, v in spec.items() if k not in ("version", "files")}}
    write_manifest({"models": models}, root)
    return root


def _space(encoder_bytes, version="1.0.0"):
    import hashlib

    return {"autoencoder_version": version, "encoder_sha256": hashlib.sha256(encoder_bytes).hexdigest(), "latent_shape": [4, 2]}


def test_install_copies_an_entrys_files_replaces_its_manifest_entry_and_removes_what_only_the_old_named(tmp_path, capsys):
    from service.inference.models import model_entry, read_manifest

    served = _model_folder(tmp_path / "served", {
        "pattern-autoencoder": {"version": "1.0.0", "latent_shape": [4, 2], "files": {
            "encoder": ("enc.onnx", b"encoder one"), "decoder": ("dec.onnx", b"decoder one"), "old": ("old.bin", b"x")}},
        "pattern-diffusion": {"version": "2.0.0", "latent_space": _space(b"encoder one"), "files": {"step": ("dit.onnx", b"dit")}},
    })
    candidate = _model_folder(tmp_path / "candidate", {
        "pattern-autoencoder": {"version": "1.1.0", "latent_shape": [4, 2], "latent_space": _space(b"encoder one"), "files": {
            "encoder": ("enc.onnx", b"encoder one"), "decoder": ("dec.onnx", b"decoder two")}},
    })
    assert main(["install", "pattern-autoencoder", "--from", str(candidate), "--model-dir", str(served)]) == 0
    out = capsys.readouterr().out
    assert "installed pattern-autoencoder 1.1.0" in out and "(was 1.0.0)" in out
    assert "1 files copied, 1 unchanged, 1 removed" in out
    entry = model_entry("pattern-autoencoder", served)  # every file matches its sha256
    assert entry["version"] == "1.1.0" and (served / "dec.onnx").read_bytes() == b"decoder two"
    assert not (served / "old.bin").exists() and not list(served.glob("*.installing"))
    assert read_manifest(served)["models"]["pattern-diffusion"]["version"] == "2.0.0"  # the other entries stay


def test_install_refuses_an_autoencoder_of_another_latent_space_than_the_installed_generators_and_writes_nothing(tmp_path, capsys):
    served = _model_folder(tmp_path / "served", {
        "pattern-autoencoder": {"version": "1.0.0", "latent_shape": [4, 2], "files": {"encoder": ("enc.onnx", b"encoder one")}},
        "pattern-diffusion": {"version": "2.0.0", "latent_space": _space(b"encoder one"), "files": {"step": ("dit.onnx", b"dit")}},
    })
    before = {p.name: p.read_bytes() for p in served.iterdir()}
    candidate = _model_folder(tmp_path / "candidate", {
        "pattern-autoencoder": {"version": "2.0.0", "latent_shape": [4, 2], "files": {"encoder": ("enc.onnx", b"encoder two")}},
        "pattern-diffusion": {"version": "3.0.0", "latent_space": _space(b"encoder two", "2.0.0"), "files": {"step": ("dit.onnx", b"dit 3")}},
    })
    assert main(["install", "pattern-autoencoder", "--from", str(candidate), "--model-dir", str(served)]) == 2
    err = capsys.readouterr().err
    assert "pattern-diffusion 2.0.0 was trained on the codes of pattern-autoencoder 1.0.0" in err and "nothing was installed" in err
    assert {p.name: p.read_bytes() for p in served.iterdir()} == before
    # Installed together, the new latent space comes with the generator trained in it.
    assert main(["install", "pattern-autoencoder", "pattern-diffusion", "--from", str(candidate), "--model-dir", str(served)]) == 0
    assert (served / "dit.onnx").read_bytes() == b"dit 3" and (served / "enc.onnx").read_bytes() == b"encoder two"


def test_install_refuses_a_missing_entry_a_file_off_its_sha256_and_a_file_another_model_names(tmp_path, capsys):
    served = _model_folder(tmp_path / "served", {
        "text-encoder": {"version": "1.0.0", "files": {"weights": ("shared.bin", b"text")}},
    })
    candidate = _model_folder(tmp_path / "candidate", {
        "sketch-reader": {"version": "1.0.0", "files": {"weights": ("shared.bin", b"reader")}},
        "sketch-slot-reader": {"version": "1.0.0", "files": {"weights": ("slots.onnx", b"slots")}},
    })
    args = ["--from", str(candidate), "--model-dir", str(served)]
    assert main(["install", "pattern-diffusion", *args]) == 2
    assert "'pattern-diffusion' is not installed in" in capsys.readouterr().err
    assert main(["install", "sketch-reader", *args]) == 2
    assert "sketch-reader's file shared.bin would overwrite the text-encoder file" in capsys.readouterr().err
    (candidate / "slots.onnx").write_bytes(b"changed after export")
    assert main(["install", "sketch-slot-reader", *args]) == 2
    assert "does not match its sha256" in capsys.readouterr().err
    assert main(["install", "sketch-slot-reader", "--from", str(served), "--model-dir", str(served)]) == 2
    assert (served / "shared.bin").read_bytes() == b"text" and not (served / "slots.onnx").exists()
