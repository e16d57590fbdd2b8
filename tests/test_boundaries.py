import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_the_runtime_never_imports_torch_or_model_export():
    code = (
        "import sys, service.app, service.cli, service.pattern.render, service.pattern.standardization, service.inference.autoencoder, service.pattern.postprocess, service.pattern.metrics;"
        "bad = [m for m in sys.modules if m.split('.')[0] in ('torch', 'model_export')];"
        "print(bad); sys.exit(1 if bad else 0)"
    )
    result = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr


def test_service_sources_do_not_name_model_export_or_torch():
    for path in (ROOT / "service").rglob("*.py"):
        text = path.read_text()
        assert "import torch" not in text and "model_export" not in text.replace("`model_export`", ""), path
