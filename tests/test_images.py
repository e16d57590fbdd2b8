"""Safe decoding of uploaded sketches (service/conditions/images.py)."""

import io

import pytest
from PIL import Image

from api_support import jpeg_bytes, png_bytes
from service.conditions.images import MAX_IMAGE_PIXELS, ImageDecodeError, decode_upload


def test_png_and_jpeg_decode_fully():
    for data, fmt in ((png_bytes((40, 30)), "PNG"), (jpeg_bytes((40, 30)), "JPEG")):
        image = decode_upload(data, "sketch")
        assert image.format == fmt and image.size == (40, 30)


@pytest.mark.parametrize("fmt", ["GIF", "BMP", "TIFF"])
def test_other_formats_are_refused(fmt):
    buffer = io.BytesIO()
    Image.new("L", (8, 8)).save(buffer, format=fmt)
    with pytest.raises(ImageDecodeError, match="not a PNG or JPEG"):
        decode_upload(buffer.getvalue(), "sketch")


def test_a_truncated_file_is_refused_with_its_field():
    with pytest.raises(ImageDecodeError) as error:
        decode_upload(jpeg_bytes((200, 200))[:300], "sketch_back")
    assert error.value.field == "sketch_back" and "truncated" in error.value.message


@pytest.mark.parametrize("side", [6000, 8000])  # past the limit (Pillow warns), past twice the limit (Pillow raises)
def test_a_decompression_bomb_is_refused_before_its_pixels_are_decoded(side):
    assert side * side > MAX_IMAGE_PIXELS
    with pytest.raises(ImageDecodeError, match="pixels"):
        decode_upload(png_bytes((side, side)), "sketch")


def test_pillow_limit_is_set_and_its_warning_is_an_error():
    assert Image.MAX_IMAGE_PIXELS == MAX_IMAGE_PIXELS
    with pytest.raises(Image.DecompressionBombWarning):
        Image.open(io.BytesIO(png_bytes((6000, 6000))))


def test_empty_and_garbage_bytes_are_refused():
    with pytest.raises(ImageDecodeError, match="empty"):
        decode_upload(b"", "sketch")
    with pytest.raises(ImageDecodeError, match="not a PNG or JPEG"):
        decode_upload(b"\x89PNG\r\n\x1a\n" + b"\0" * 10, "sketch")
