"""Safe decoding of uploaded images (sketches): PNG or JPEG only, bounded pixel count, fully read.

Pillow decodes lazily and trusts a file's header; an upload is therefore opened with the allowed formats
only, its size checked against `MAX_IMAGE_PIXELS` before any pixel is decoded, and then loaded in full so
that a truncated or corrupt file fails here, with the field it came from, and not later in a model.
"""

from __future__ import annotations

import io
import warnings

from PIL import Image, UnidentifiedImageError

ALLOWED_FORMATS = ("PNG", "JPEG")
MAX_IMAGE_PIXELS = 25_000_000  # 25 megapixels: a phone photo of a drawing passes, a decompression bomb does not

# Pillow warns past MAX_IMAGE_PIXELS and raises only past twice that; both are errors for an upload.
Image.MAX_IMAGE_PIXELS = MAX_IMAGE_PIXELS
warnings.simplefilter("error", Image.DecompressionBombWarning)


class ImageDecodeError(ValueError):
    """An upload that is not a complete PNG or JPEG image of an allowed size; `field` names the input."""

    def __init__(self, field_name: str, message: str):
        super().__init__(f"{field_name}: {message}")
        self.field = field_name
        self.message = message


def decode_upload(data: bytes, field: str) -> Image.Image:
    """The decoded image of an uploaded PNG or JPEG file, or `ImageDecodeError` saying what is wrong with it."""
    if not data:
        raise ImageDecodeError(field, "the file is empty")
    try:
        image = Image.open(io.BytesIO(data), formats=ALLOWED_FORMATS)
    except UnidentifiedImageError:
        raise ImageDecodeError(field, "not a PNG or JPEG image") from None
    except (Image.DecompressionBombError, Image.DecompressionBombWarning):
        raise ImageDecodeError(field, f"the image has more than {MAX_IMAGE_PIXELS:,} pixels") from None
    except (OSError, SyntaxError, ValueError, EOFError) as error:  # a header Pillow cannot read
        raise ImageDecodeError(field, f"the image is truncated or its header is corrupt ({error})") from None
    width, height = image.size
    if width < 1 or height < 1 or width * height > MAX_IMAGE_PIXELS:
        raise ImageDecodeError(field, f"the image is {width} x {height} pixels; at most {MAX_IMAGE_PIXELS:,} pixels are allowed")
    try:
        image.load()
    except (Image.DecompressionBombError, Image.DecompressionBombWarning):
        raise ImageDecodeError(field, f"the image has more than {MAX_IMAGE_PIXELS:,} pixels") from None
    except (OSError, SyntaxError, ValueError, EOFError, MemoryError) as error:  # truncated or corrupt pixel data
        raise ImageDecodeError(field, f"the image is truncated or corrupt ({error})") from None
    return image
