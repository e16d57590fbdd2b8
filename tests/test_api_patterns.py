"""/encode, /decode and /validate: the auto-encoder over HTTP, and every way a request can be wrong."""

import io
import json

import numpy as np
import pytest
from PIL import Image

from api_support import serving
from conftest import installed_version, make_skirt_document, shared_specification_files

LATENT_SHAPE = [312, 6]


@pytest.fixture(scope="module")
def client():
    with serving() as client:
        yield client


@pytest.fixture(scope="module")
def valid_latent(client):
    """The latent of a pattern that the auto-encoder reconstructs as a valid one: the hand-made skirt, else a real one."""
    documents = [make_skirt_document()] + [json.loads(p.read_text()) for p in shared_specification_files()[:10]]
    for document in documents:
        latent = client.post("/encode", json=document).json()["latent"]
        if client.post("/decode", json={"latent": latent}).status_code == 200:
            return latent
    pytest.skip("neither the hand-made skirt nor the first ten real patterns reconstruct validly")


def problems(response) -> list[dict]:
    assert response.status_code == 422, response.text
    body = response.json()
    assert set(body) == {"detail", "problems"} and body["problems"]
    assert all(set(p) == {"where", "what"} for p in body["problems"])
    return body["problems"]


# ---------------------------------------------------------------- /encode


def test_encode_returns_the_latent_its_shape_and_the_model(client, skirt_document):
    response = client.post("/encode", json=skirt_document)
    assert response.status_code == 200
    body = response.json()
    assert body["shape"] == LATENT_SHAPE
    assert [len(body["latent"]), len(body["latent"][0])] == LATENT_SHAPE
    assert {v for row in body["latent"] for v in row} <= {-1.0, -0.5, 0.0, 0.5, 1.0}  # the FSQ grid (2 levels)
    assert body["model"] == {"name": "pattern-autoencoder", "version": installed_version("pattern-autoencoder")}


def test_encode_gives_the_encoders_codes_and_searches_codes_that_decode_as_close_or_closer_when_asked(client):
    from service.pattern.metrics import ReconstructionScores
    from service.pattern.spec import parse_specification

    documents = [json.loads(p.read_text()) for p in shared_specification_files()[:3]] or [make_skirt_document()]
    for document in documents:
        encoded = client.post("/encode", json=document).json()
        searched = client.post("/encode", params={"search_steps": 20}, json=document).json()
        moved = client.post("/encode", params={"search_steps": 20, "move_steps": 20}, json=document).json()
        assert encoded["search_steps"] == 0 and searched["search_steps"] == 20
        assert (encoded["move_steps"], searched["move_steps"], moved["move_steps"]) == (0, 0, 20)
        for body in (searched, moved):
            assert {v for row in body["latent"] for v in row} <= {-1.0, -0.5, 0.0, 0.5, 1.0}
        ranks = []
        for body in (encoded, searched, moved):
            decoded = client.post("/decode", json={"latent": body["latent"]})
            assert decoded.status_code == 200
            scores = ReconstructionScores()
            scores.add(parse_specification(document), parse_specification(decoded.json()), True)
            ranks.append(scores.rank())
        assert ranks[2] >= ranks[1] >= ranks[0]


@pytest.mark.parametrize("query, steps", [("search_steps", "-1"), ("search_steps", "201"), ("search_steps", "many"),
                                          ("search_steps", "2.5"), ("move_steps", "-3"), ("move_steps", "401")])
def test_encode_refuses_steps_out_of_range_naming_the_query(client, skirt_document, query, steps):
    found = problems(client.post("/encode", params={query: steps}, json=skirt_document))
    assert [p["where"] for p in found] == [f"query.{query}"]


def test_encode_without_a_decoder_gradient_is_503_only_when_a_search_is_asked(skirt_document, monkeypatch):
    from service.inference.autoencoder import PatternAutoEncoderRuntime

    loaded = PatternAutoEncoderRuntime.__init__

    def without_gradient(self, *args, **kwargs):
        loaded(self, *args, **kwargs)
        self.gradient = None  # an entry exported before the gradient graph existed

    monkeypatch.setattr(PatternAutoEncoderRuntime, "__init__", without_gradient)
    with serving() as client:
        response = client.post("/encode", params={"search_steps": 10}, json=skirt_document)
        assert response.status_code == 503 and "search_steps=0 and move_steps=0" in response.json()["detail"]
        assert client.post("/encode", json=skirt_document).status_code == 200


def test_encode_is_deterministic(client, skirt_document):
    assert client.post("/encode", json=skirt_document).content == client.post("/encode", json=skirt_document).content


def test_encode_of_an_invalid_pattern_is_422_with_where_and_what(client, skirt_document):
    skirt_document["pattern"]["panels"]["skirt_front"]["edges"] = skirt_document["pattern"]["panels"]["skirt_front"]["edges"][:2]
    found = problems(client.post("/encode", json=skirt_document))
    assert {"where": "pattern.panels.skirt_front.edges", "what": "a panel needs at least 3 edges, it has 2"} in found


def test_encode_of_a_document_that_is_no_specification_names_the_missing_fields(client):
    found = problems(client.post("/encode", json={"panels": {}}))
    assert any(p["where"] == "pattern" and "required" in p["what"].lower() for p in found)


def test_encode_reports_wrong_types_where_they_are(client, skirt_document):
    skirt_document["pattern"]["panels"]["skirt_front"]["vertices"][0] = ["a", 0.25]
    found = problems(client.post("/encode", json=skirt_document))
    assert any(p["where"].startswith("pattern.panels.skirt_front.vertices.0") for p in found)


@pytest.mark.parametrize("number", [b"NaN", b"Infinity", b"-Infinity", b"1e400"])
def test_encode_reports_non_finite_numbers(client, skirt_document, number):
    text = json.dumps(skirt_document).replace('"translation": [-10.0', '"translation": [' + number.decode(), 1)
    found = problems(client.post("/encode", content=text.encode(), headers={"content-type": "application/json"}))
    assert any("finite" in p["what"] for p in found)


def test_encode_reports_a_huge_integer(client, skirt_document):
    skirt_document["pattern"]["panels"]["skirt_front"]["translation"][0] = 10 ** 400
    problems(client.post("/encode", json=skirt_document))


@pytest.mark.parametrize("body", [b'{"pattern": ', b"not json", b"[" * 100_000, b'{"x": ' + b"1" * 5000 + b"}"])
def test_encode_of_malformed_json_is_422(client, body):
    found = problems(client.post("/encode", content=body, headers={"content-type": "application/json"}))
    assert found[0]["where"] == "body"


def test_encode_of_a_pattern_the_representation_cannot_hold_is_422(client, skirt_document):
    panels = skirt_document["pattern"]["panels"]
    panels["my_cape"] = panels.pop("skirt_front")
    skirt_document["pattern"]["stitches"] = []
    skirt_document["pattern"]["panel_order"] = []
    found = problems(client.post("/encode", json=skirt_document))
    assert "my_cape" in found[0]["what"]


def test_a_body_over_10_mb_is_413(client):
    body = b'{"pattern": "' + b"x" * (10 * 1024 * 1024) + b'"}'
    response = client.post("/encode", content=body, headers={"content-type": "application/json"})
    assert response.status_code == 413
    assert response.json() == {"detail": "the request body is larger than 10 MB"}


def test_a_streamed_body_over_10_mb_is_413(client):
    def chunks():
        for _ in range(11):
            yield b"x" * (1024 * 1024)

    response = client.post("/encode", content=chunks(), headers={"content-type": "application/json"})
    assert response.status_code == 413 and "10 MB" in response.json()["detail"]


# ---------------------------------------------------------------- /decode


@pytest.mark.parametrize("latent", [[], [[0.0] * 6] * 311, [[0.0] * 5] * 312, [[0.0] * 6] * 311 + [[0.0] * 7], [1.0, 2.0]])
def test_decode_of_a_latent_of_the_wrong_shape_is_422(client, latent):
    found = problems(client.post("/decode", json={"latent": latent}))
    assert found[0]["where"].startswith("latent")


@pytest.mark.parametrize("value", ["NaN", "Infinity", "1e999"])
def test_decode_of_a_non_finite_latent_is_422(client, value):
    rows = ",".join(["[0,0,0,0,0,0]"] * 311 + [f"[0,0,0,0,0,{value}]"])
    found = problems(client.post("/decode", content=f'{{"latent": [{rows}]}}'.encode(), headers={"content-type": "application/json"}))
    assert found == [{"where": "latent", "what": "latent values must be finite numbers"}]


def test_decode_of_an_unknown_field_or_wrong_type_is_422(client):
    problems(client.post("/decode", json={"latent": [[0.0] * 6] * 312, "extra": 1}))
    problems(client.post("/decode", json={"latent": "zeros"}))
    problems(client.post("/decode", json=[1, 2]))


def test_decode_never_returns_a_pattern_that_is_invalid_after_repair(client):
    # Codes drawn at random from the grid, one of the few draws whose decoding stays invalid (auto-encoder 1.6.1: the
    # only one of grid seeds 0-59, a cuff whose outline folds over 26 cm^2; seed 9 was one for 1.3.0's and 1.3.1's
    # decoders, a gore of 0.3 cm^2, and seed 1 for 1.2.0's, a cuff of 0.5 cm^2). (A constant latent,
    # [[-1] * 6] * 312, was one until a panel in a slot its bottom lacks was dropped at decoding.)
    latent = np.random.default_rng(11).choice([-1.0, -0.5, 0.0, 0.5, 1.0], size=(312, 6)).tolist()
    response = client.post("/decode", json={"latent": latent})
    found = problems(response)
    assert "not valid even after repair" in response.json()["detail"]
    assert found[0]["where"].startswith("pattern")


def test_decode_returns_a_valid_specification(client, valid_latent):
    response = client.post("/decode", json={"latent": valid_latent})
    assert response.status_code == 200 and response.headers["content-type"] == "application/json"
    report = client.post("/validate", json=response.json()).json()
    assert report == {"valid": True, "problems": []}


def test_decode_is_deterministic(client, valid_latent):
    assert client.post("/decode", json={"latent": valid_latent}).content == client.post("/decode", json={"latent": valid_latent}).content


@pytest.mark.parametrize("view", ["flat", "front", "back"])
def test_decode_renders_svg_in_each_view(client, valid_latent, view):
    response = client.post(f"/decode?format=svg&view={view}", json={"latent": valid_latent})
    assert response.status_code == 200 and response.headers["content-type"] == "image/svg+xml"
    assert response.text.lstrip().startswith("<svg") or "<svg" in response.text[:200]


def test_decode_renders_png(client, valid_latent):
    response = client.post("/decode?format=png", json={"latent": valid_latent})
    assert response.status_code == 200 and response.headers["content-type"] == "image/png"
    assert Image.open(io.BytesIO(response.content)).format == "PNG"


@pytest.mark.parametrize("query", ["format=pdf", "view=side"])
def test_decode_of_an_unknown_format_or_view_is_422(client, query):
    found = problems(client.post(f"/decode?{query}", json={"latent": [[0.0] * 6] * 312}))
    assert found[0]["where"] == "query." + query.split("=")[0]


# ---------------------------------------------------------------- /validate


def test_validate_of_a_json_array_is_422(client):
    assert problems(client.post("/validate", json=[1, 2, 3]))[0]["where"] == "body"
