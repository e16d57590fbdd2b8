"""The generator evaluation's attribute accuracy compares with what was asked (issue 5: "the prompt's")."""

from model_export.diffusion.evaluate import asked_attributes
from service.conditions.attributes import GarmentAttributes, attribute_agreement
from service.conditions.captions import prompt_attributes
from service.inference.pipeline import GenerationRequest

DESIGN = GarmentAttributes(kind="top", top="shirt", bottom="none", sleeve_length="sleeveless", left_sleeve_length="sleeveless",
                           neckline="V", left_neckline="V", back_neckline="round", collar="none", hood=False)


def test_a_prompt_is_held_to_what_it_states_and_not_to_the_rest_of_the_design():
    request = GenerationRequest(prompt="A sleeveless top.")
    asked = asked_attributes(request, DESIGN)
    assert asked == prompt_attributes("A sleeveless top.")
    assert asked.known()["sleeve_length"] == "sleeveless"
    # the design's V neckline is not in the prompt: a generated round neckline is not a miss
    assert "neckline" not in asked.known() and "back_neckline" not in asked.known()
    generated = GarmentAttributes(kind="top", top="shirt", bottom="none", sleeve_length="sleeveless", neckline="round")
    assert all(attribute_agreement(generated, asked).values())
    assert not all(attribute_agreement(generated, DESIGN).values())


def test_without_a_prompt_the_design_is_what_was_asked():
    assert asked_attributes(GenerationRequest(prompt=None), DESIGN) is DESIGN


def test_an_evaluation_is_recorded_under_its_conditions_and_keeps_the_others(tmp_path):
    import shutil

    from model_export.diffusion.evaluate import record_generation_metrics
    from service.inference.models import MODEL_DIR, read_manifest
    from service.inference.pipeline import DIFFUSION

    shutil.copy(MODEL_DIR / "manifest.json", tmp_path / "manifest.json")
    before = read_manifest(tmp_path)["models"][DIFFUSION].get("metrics", {})
    result = {"metrics": {"panel_acc": 0.5, "failure_rate": 0.0}, "attributes": {"hood": 1.0}, "attributes_design": {"hood": 0.5}}
    record_generation_metrics(tmp_path, ("text", "body"), result, split="validation", data="somewhere", steps=12, guidance=3.0,
                              bare=True)
    after = read_manifest(tmp_path)["models"][DIFFUSION]["metrics"]
    assert after["text,body (bare)"] == {"panel_acc": 0.5, "failure_rate": 0.0, "attributes": {"hood": 1.0},
                                         "attributes_design": {"hood": 0.5}, "split": "validation", "data": "somewhere",
                                         "steps": 12, "guidance": 3.0}
    assert {k: v for k, v in after.items() if k != "text,body (bare)"} == before
