import json

from conftest import needs_shared_data, shared_specification_files
from service.pattern.spec import (
    SpecificationError, load_specification, parse_specification, specification_json, specification_to_dict, stitch_is_right_wrong,
)

import pytest


@needs_shared_data
def test_every_shared_specification_is_written_back_as_read():
    for path in shared_specification_files():
        document = json.loads(path.read_text())
        assert specification_to_dict(parse_specification(document)) == document, path


def test_the_json_bytes_are_the_dict_written_compactly(skirt_document):
    spec = parse_specification(skirt_document)
    written = specification_json(spec)
    assert json.loads(written) == specification_to_dict(spec) == skirt_document
    assert b": " not in written and b", " not in written  # compact, as a response body
    assert specification_json(parse_specification(json.loads(written))) == written  # stable bytes


def test_optional_fields_stay_absent_and_unknown_keys_are_kept(skirt_document):
    skirt_document["pattern"]["panels"]["skirt_front"]["edges"][1]["score"] = 0.5
    skirt_document["extra_field"] = {"kept": True}
    out = specification_to_dict(parse_specification(skirt_document))
    assert out == skirt_document
    assert "curvature" not in out["pattern"]["panels"]["skirt_front"]["edges"][0]
    assert "label" not in out["pattern"]["panels"]["skirt_front"]["edges"][1]


def test_right_wrong_is_the_optional_third_stitch_element(skirt_spec):
    assert [stitch_is_right_wrong(s) for s in skirt_spec.pattern.stitches] == [False, True]


def test_null_design_parameters_survive(skirt_document):
    skirt_document["parameters"] = {"length": None, "nested": {"a": None}}
    assert specification_to_dict(parse_specification(skirt_document))["parameters"] == skirt_document["parameters"]


@pytest.mark.parametrize(
    "corrupt, where",
    [
        (lambda d: d["pattern"]["panels"]["skirt_front"]["edges"][2]["curvature"].update(type="spline"), "curvature"),
        (lambda d: d["pattern"]["panels"]["skirt_front"].pop("vertices"), "vertices"),
        (lambda d: d["pattern"]["stitches"][0].append("inside_out"), "stitches"),
        (lambda d: d["pattern"]["panels"]["skirt_front"].update(translation=[1, 2]), "translation"),
    ],
)
def test_malformed_documents_are_rejected_with_their_location(skirt_document, corrupt, where):
    corrupt(skirt_document)
    with pytest.raises(SpecificationError) as error:
        parse_specification(skirt_document)
    assert any(where in w for w, _ in error.value.problems)


def test_unreadable_file_is_a_specification_error(tmp_path):
    path = tmp_path / "x_specification.json"
    path.write_text("{not json")
    with pytest.raises(SpecificationError):
        load_specification(path)
