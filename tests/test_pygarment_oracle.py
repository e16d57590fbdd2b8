"""GarmentCode's own library loads and renders what we decode: the compatibility oracle."""

import pytest

from pygarment_oracle import load_pygarment
from service.pattern.representation import decode_pattern, encode_pattern
from service.pattern.spec import dump_specification

try:
    load_pygarment()
    from pygarment.pattern.wrappers import VisPattern
except ImportError as error:  # pragma: no cover - the test setup installs it
    pytest.skip(f"pygarment is not installed ({error}); scripts/test.sh installs it", allow_module_level=True)


def _oracle_round(spec, tmp_path, name):
    path = tmp_path / f"{name}_specification.json"
    dump_specification(decode_pattern(encode_pattern(spec)), path)
    pattern = VisPattern(str(path))
    pattern.serialize(str(tmp_path), to_subfolder=False, tag="_oracle", with_3d=False, with_text=False, view_ids=False)
    return pattern


def test_pygarment_loads_and_renders_a_decoded_hand_made_pattern(skirt_spec, tmp_path):
    pattern = _oracle_round(skirt_spec, tmp_path, "skirt")
    assert set(pattern.pattern["panels"]) == {"skirt_front", "skirt_back"}
    assert len(pattern.pattern["stitches"]) == 2
    assert (tmp_path / "skirt__oracle_pattern.png").stat().st_size > 0


def test_pygarment_loads_and_renders_decoded_real_patterns(shared_specs, tmp_path):
    step = max(1, len(shared_specs) // 25)
    for path, spec in shared_specs[::step]:
        pattern = _oracle_round(spec, tmp_path, path.parent.name)
        assert set(pattern.panel_order()) == set(spec.pattern.panels)
        assert (tmp_path / f"{path.parent.name}__oracle_pattern.svg").stat().st_size > 0
