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
