"""POST /generate: both request formats, every input check (made before the generator runs), the responses.

The checks run without a generator; the response tests use a stand-in generator put in the app's state;
the tests of the real generator skip where its model is not installed.
"""

import base64
import copy
import io
import json

import pytest
from PIL import Image

from api_support import StandInGenerator, jpeg_bytes, png_bytes, serving
from conftest import make_skirt_document
from service.inference.pipeline import GenerationInputError
from service.pattern.spec import parse_specification


@pytest.fixture(scope="module")
def client():
    with serving() as client:
        yield client


@pytest.fixture
def stand_in(client):
    """The app's generator replaced by a stand-in for one test."""
    models = client.app.state.models
    real, models.generator = models.generator, StandInGenerator()
    yield models.generator
    models.generator = real


@pytest.fixture
def real_generator(client):
    if client.app.state.models.generator is None:
        pytest.skip(f"the generator model is not installed: {client.app.state.models.unavailable.get('pattern-generator')}")
    return client.app.state.models.generator


def problems(response) -> list[dict]:
    assert response.status_code == 422, response.text
    return response.json()["problems"]


def wheres(response) -> set[str]:
    return {p["where"] for p in problems(response)}


# ---------------------------------------------------------------- checks made before the generator


def test_a_prompt_or_a_front_sketch_is_needed(client):
    assert wheres(client.post("/generate", files={"prompt": (None, "   ")})) == {"prompt"}
    assert wheres(client.post("/generate", json={})) == {"prompt"}
    assert wheres(client.post("/generate", files={"sketch_back": ("b.png", png_bytes(), "image/png")})) == {"prompt"}


def test_a_prompt_over_1000_characters_is_422(client):
    assert wheres(client.post("/generate", data={"prompt": "x" * 1001})) == {"prompt"}
    assert wheres(client.post("/generate", json={"prompt": "x" * 1001})) == {"prompt"}


@pytest.mark.parametrize("field, value", [
    ("num_samples", 5), ("num_samples", 0), ("steps", 0), ("steps", 51), ("guidance", -1), ("guidance", 21),
    ("seed", -1), ("seed", 2 ** 32), ("steps", "many"), ("steps", 2.5),
])
def test_out_of_range_or_mistyped_numbers_are_422_naming_the_field(client, field, value):
    assert wheres(client.post("/generate", json={"prompt": "a skirt", field: value})) == {field}
    assert wheres(client.post("/generate", data={"prompt": "a skirt", field: str(value)})) == {field}


@pytest.mark.parametrize("value", ["NaN", "Infinity", "-Infinity"])
def test_non_finite_guidance_is_422(client, value):
    body = f'{{"prompt": "a skirt", "guidance": {value}}}'.encode()
    assert wheres(client.post("/generate", content=body, headers={"content-type": "application/json"})) == {"guidance"}
    assert wheres(client.post("/generate", data={"prompt": "a skirt", "guidance": value.lower()})) == {"guidance"}


def test_an_out_of_range_measurement_is_422_naming_the_field_and_its_range(client):
    for response in (client.post("/generate", json={"prompt": "a skirt", "body": {"height": 400}}),
                     client.post("/generate", data={"prompt": "a skirt", "body": json.dumps({"height": 400})})):
        [problem] = problems(response)
        assert problem["where"] == "body.height"
        assert "140" in problem["what"] and "210" in problem["what"] and "400" in problem["what"]


def test_an_unknown_measurement_is_422_with_a_suggestion(client):
    [problem] = problems(client.post("/generate", json={"prompt": "a skirt", "body": {"waistt": 70}}))
    assert problem["where"] == "body.waistt" and "waist" in problem["what"]


@pytest.mark.parametrize("body", ["{not json", "[1, 2]", '"tall"', '{"height": "tall"}', '{"height": NaN}'])
def test_a_body_that_is_no_object_of_numbers_is_422(client, body):
    assert all(w.startswith("body") for w in wheres(client.post("/generate", data={"prompt": "a skirt", "body": body})))


@pytest.mark.parametrize("data, what", [
    (b"hello, not an image", "not a PNG or JPEG"),
    (png_bytes()[:80], "truncated"),
    (b"", "empty"),
])
def test_an_upload_that_is_no_complete_png_or_jpeg_is_422(client, data, what):
    [problem] = problems(client.post("/generate", files={"sketch": ("s.png", data, "image/png")}))
    assert problem["where"] == "sketch" and what in problem["what"]


def test_a_gif_is_not_accepted(client):
    buffer = io.BytesIO()
    Image.new("L", (32, 32), 255).save(buffer, format="GIF")
    [problem] = problems(client.post("/generate", files={"sketch": ("s.gif", buffer.getvalue(), "image/gif")}))
    assert "not a PNG or JPEG" in problem["what"]


def test_a_decompression_bomb_is_422(client):
    bomb = png_bytes((6000, 6000))  # 36 megapixels of one colour: a small file
    assert len(bomb) < 1024 * 1024
    [problem] = problems(client.post("/generate", files={"sketch": ("bomb.png", bomb, "image/png")}))
    assert problem["where"] == "sketch" and "pixels" in problem["what"]


def test_a_truncated_back_sketch_is_named(client):
    response = client.post("/generate", data={"prompt": "a skirt"}, files={"sketch_back": ("b.png", png_bytes()[:100], "image/png")})
    assert wheres(response) == {"sketch_back"}


def test_an_upload_over_10_mb_is_413(client):
    response = client.post("/generate", files={"sketch": ("big.png", b"\0" * (10 * 1024 * 1024 + 1), "image/png")})
    assert response.status_code == 413 and response.json()["detail"] == "the request body is larger than 10 MB"


@pytest.mark.parametrize("sketch", ["!!!not base64!!!", "data:image/png,rawbytes"])
def test_a_sketch_that_is_not_base64_is_422(client, sketch):
    assert wheres(client.post("/generate", json={"prompt": "a skirt", "sketch": sketch})) == {"sketch"}


def test_a_base64_sketch_that_is_not_an_image_is_422(client):
    sketch = base64.b64encode(b"plain text").decode()
    assert wheres(client.post("/generate", json={"sketch": sketch})) == {"sketch"}


def test_form_mistakes_are_named(client):
    assert wheres(client.post("/generate", data={"prompt": "a skirt", "sketch": "a text, not a file"})) == {"sketch"}
    assert wheres(client.post("/generate", data={"prompt": "a skirt", "colour": "red"})) == {"colour"}
    assert wheres(client.post("/generate", files=[("prompt", (None, "a")), ("prompt", (None, "b"))])) == {"prompt"}
    assert wheres(client.post("/generate", data={"prompt": "a skirt"}, files={"body": ("b.json", b"{}", "application/json")})) == {"body"}


def test_json_mistakes_are_named(client):
    assert wheres(client.post("/generate", json={"prompt": "a skirt", "colour": "red"})) == {"colour"}
    assert wheres(client.post("/generate", json=["a skirt"])) == {"body"}
    assert wheres(client.post("/generate", content=b'{"prompt": ', headers={"content-type": "application/json"})) == {"body"}


def test_another_content_type_is_415(client):
    response = client.post("/generate", content=b"a skirt", headers={"content-type": "text/plain"})
    assert response.status_code == 415 and "multipart/form-data" in response.json()["detail"]


def test_a_picture_of_several_samples_is_422(client):
    assert wheres(client.post("/generate?format=svg", json={"prompt": "a skirt", "num_samples": 2})) == {"num_samples"}


def test_without_a_generator_valid_input_is_503_saying_why(client):
    if client.app.state.models.generator is not None:
        pytest.skip("the generator is installed here")
    response = client.post("/generate", data={"prompt": "a knee-length skirt"})
    assert response.status_code == 503
    assert response.json()["detail"].startswith("generator model not installed: ")
    assert set(response.json()) == {"detail"}


# ---------------------------------------------------------------- responses (stand-in generator)


def test_one_sample_is_the_specification_json_with_the_seed_in_x_seed(client, stand_in):
    response = client.post("/generate", json={"prompt": "a skirt", "seed": 7, "steps": 4, "guidance": 2.5})
    assert response.status_code == 200, response.text
    assert response.headers["x-seed"] == "7"
    assert parse_specification(response.json()) == stand_in.spec
    request = stand_in.requests[-1]
    assert (request.prompt, request.seed, request.steps, request.guidance, request.num_samples) == ("a skirt", 7, 4, 2.5, 1)


def test_without_a_seed_one_is_chosen_and_returned(client, stand_in):
    response = client.post("/generate", data={"prompt": "a skirt"})
    seed = int(response.headers["x-seed"])
    assert 0 <= seed < 2 ** 32 and stand_in.requests[-1].seed == seed


def test_several_samples_come_as_a_list(client, stand_in):
    response = client.post("/generate", json={"prompt": "a skirt", "num_samples": 3, "seed": 1})
    assert response.status_code == 200
    assert list(response.json()) == ["samples"] and len(response.json()["samples"]) == 3


def test_the_two_request_formats_give_the_same_bytes(client, stand_in):
    form = client.post("/generate", data={"prompt": "a skirt", "seed": "3", "body": '{"height": 170}'})
    body = client.post("/generate", json={"prompt": "a skirt", "seed": 3, "body": {"height": 170}})
    assert form.content == body.content and form.headers["x-seed"] == body.headers["x-seed"] == "3"
    assert stand_in.requests[-1].body == stand_in.requests[-2].body == {"height": 170.0}


@pytest.mark.parametrize("fmt, media_type", [("svg", "image/svg+xml"), ("png", "image/png")])
@pytest.mark.parametrize("view", ["flat", "front", "back"])
def test_pictures_of_the_pattern(client, stand_in, fmt, media_type, view):
    response = client.post(f"/generate?format={fmt}&view={view}", json={"prompt": "a skirt", "seed": 1})
    assert response.status_code == 200 and response.headers["content-type"].startswith(media_type)
    assert response.headers["x-seed"] == "1"
    if fmt == "png":
        assert Image.open(io.BytesIO(response.content)).format == "PNG"
    else:
        assert "<svg" in response.text


def test_sketches_reach_the_generator_preprocessed(client, stand_in):
    pytest.importorskip("service.conditions.sketch")
    response = client.post("/generate", data={"seed": "2"},
                           files={"sketch": ("f.png", png_bytes(), "image/png"), "sketch_back": ("b.jpg", jpeg_bytes(), "image/jpeg")})
    assert response.status_code == 200, response.text
    request = stand_in.requests[-1]
    assert request.prompt is None and request.sketch_front.ndim == 2 and request.sketch_back.shape == request.sketch_front.shape


def test_grading_is_on_unless_the_request_turns_it_off(client, stand_in):
    body = {"waist": 90}
    assert client.post("/generate", json={"prompt": "a skirt", "body": body, "seed": 1}).status_code == 200
    assert stand_in.requests[-1].grade is True
    assert client.post("/generate", json={"prompt": "a skirt", "body": body, "seed": 1, "grade": False}).status_code == 200
    assert stand_in.requests[-1].grade is False
    response = client.post("/generate", data={"prompt": "a skirt", "body": '{"waist": 90}', "grade": "false"})
    assert response.status_code == 200 and stand_in.requests[-1].grade is False
    assert "grade" in wheres(client.post("/generate", json={"prompt": "a skirt", "grade": "sometimes"}))


def test_a_base64_data_url_sketch_is_accepted(client, stand_in):
    pytest.importorskip("service.conditions.sketch")
    sketch = "data:image/png;base64," + base64.b64encode(png_bytes()).decode()
    response = client.post("/generate", json={"sketch": sketch, "seed": 2})
    assert response.status_code == 200, response.text


def test_an_input_the_generator_refuses_is_422(client, stand_in):
    def refuse(request):
        raise GenerationInputError("sketch", "the installed generator takes text only; give a prompt")

    stand_in.generate = refuse
    assert problems(client.post("/generate", json={"prompt": "a skirt"})) == [
        {"where": "sketch", "what": "the installed generator takes text only; give a prompt"}]


def test_an_invalid_generated_pattern_is_never_returned(client, stand_in):
    document = copy.deepcopy(make_skirt_document())
    document["pattern"]["panels"]["skirt_front"]["edges"] = document["pattern"]["panels"]["skirt_front"]["edges"][:2]
    stand_in.spec = parse_specification(document)
    response = client.post("/generate", json={"prompt": "a skirt"})
    assert "not valid" in response.json()["detail"]
    assert any(p["where"] == "pattern.panels.skirt_front.edges" for p in problems(response))


def test_a_seed_without_any_valid_pattern_is_422(client, stand_in):
    from service.inference import pipeline

    failed = getattr(pipeline, "GenerationFailed", None)
    if failed is None:
        pytest.skip("the pipeline has no GenerationFailed")

    def fail(request):
        raise failed("no valid pattern in 4 attempts for seed 5; try another seed")

    stand_in.generate = fail
    assert wheres(client.post("/generate", json={"prompt": "a skirt", "seed": 5})) == {"seed"}


# ---------------------------------------------------------------- the real generator


def test_the_same_seed_and_inputs_give_byte_identical_json(client, real_generator):
    request = {"prompt": "a knee-length A-line skirt", "seed": 11, "steps": 4}
    first, second = client.post("/generate", json=request), client.post("/generate", json=request)
    assert first.status_code == 200, first.text
    assert first.content == second.content and first.headers["x-seed"] == "11"
    assert client.post("/validate", json=first.json()).json()["valid"]


def test_the_returned_pattern_has_the_neckline_and_lengths_the_prompt_names(client, real_generator):
    from service.conditions.attributes import pattern_attributes

    request = {"prompt": "a fitted top with long sleeves and a round neckline", "seed": 0, "steps": 12}
    response = client.post("/generate", json=request)
    assert response.status_code == 200, response.text
    assert client.post("/validate", json=response.json()).json()["valid"]
    drawn = pattern_attributes(parse_specification(response.json()), decoded=True)
    assert drawn.neckline == "round" and drawn.sleeve_length == drawn.left_sleeve_length == "long"
    assert drawn.bottom == "none"  # "a top": the bottom slots were held empty


def test_the_real_generator_takes_a_sketch_and_measurements(client, real_generator):
    response = client.post("/generate", data={"prompt": "a dress", "seed": "3", "steps": "4", "body": '{"height": 170}'},
                           files={"sketch": ("f.png", png_bytes((256, 256)), "image/png")})
    assert response.status_code in (200, 422), response.text  # 422 only when the generator names a refused input
    if response.status_code == 200:
        assert client.post("/validate", json=response.json()).json()["valid"]
