import json

import numpy as np

from conftest import GARMENTCODEDATA, make_skirt_document, needs_shared_data
from model_export.data import encode_samples, find_samples, ids_hash, is_validation_id, split_samples


def _write_sample(root, sample_id, document):
    folder = root / sample_id
    folder.mkdir(parents=True)
    (folder / f"{sample_id}_specification.json").write_text(json.dumps(document))
    (folder / f"{sample_id}_body_measurements.yaml").write_text("body:\n  height: 170.0\n")
    return folder


def test_samples_are_found_in_the_dataset_layout_nested_or_not(tmp_path):
    _write_sample(tmp_path, "b_sample", make_skirt_document())
    _write_sample(tmp_path / "random_body", "a_sample", make_skirt_document())
    samples = find_samples(tmp_path)
    assert [s.sample_id for s in samples] == ["a_sample", "b_sample"]
    assert samples[0].load_body() == {"body": {"height": 170.0}} and samples[0].design_params is None


def test_the_split_is_a_function_of_the_id_alone():
    ids = [f"rand_{k:05d}" for k in range(4000)]
    fraction = np.mean([is_validation_id(i) for i in ids])
    assert 0.08 < fraction < 0.12
    assert [is_validation_id(i) for i in ids[:50]] == [is_validation_id(i) for i in ids[:50]]


def test_encoding_skips_what_the_representation_cannot_hold(tmp_path):
    _write_sample(tmp_path, "good", make_skirt_document())
    bad = make_skirt_document()
    bad["pattern"]["panels"]["pocket"] = bad["pattern"]["panels"].pop("skirt_back")
    bad["pattern"]["stitches"] = []
    _write_sample(tmp_path, "bad", bad)
    features, kept, skipped = encode_samples(find_samples(tmp_path))
    assert features.shape == (1, 39 * 37, 29) and kept == ["good"] and skipped == ["bad"]


@needs_shared_data
def test_the_shared_data_splits_into_disjoint_train_and_validation():
    train, validation = split_samples(find_samples(GARMENTCODEDATA))
    assert len(train) + len(validation) == 2761 and 200 < len(validation) < 350
    assert not {s.sample_id for s in train} & {s.sample_id for s in validation}
    assert ids_hash(train) != ids_hash(validation)


def _chosen_values(tree):
    """The YAML tree reduced to each parameter's chosen value, as read_design_values keeps it."""
    if isinstance(tree, dict):
        if "v" in tree and ("range" in tree or "type" in tree):
            return {"v": tree["v"]}
        return {k: _chosen_values(v) for k, v in tree.items() if isinstance(v, dict)}
    return tree


@needs_shared_data
def test_the_fast_design_reader_gives_the_values_the_yaml_parser_gives():
    from model_export.data import load_yaml, read_design_values

    files = sorted(GARMENTCODEDATA.glob("*/*_design_params.yaml"))[::25]
    for path in files:
        assert read_design_values(path) == _chosen_values(load_yaml(path)), path.name


def test_a_design_file_in_another_shape_falls_back_to_the_yaml_parser(tmp_path):
    from model_export.data import read_design_values

    path = tmp_path / "d.yaml"
    path.write_text("design:\n  meta:\n    upper:\n      v: [Shirt, FittedShirt]\n")
    assert read_design_values(path) == {"design": {"meta": {"upper": {"v": ["Shirt", "FittedShirt"]}}}}
