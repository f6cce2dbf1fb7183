"""A minimal OpenEXR writer (uncompressed scanline, float32 RGBA) for building test images in
numpy, so the tests of the image tools do not depend on the code under test to make their
inputs. Layout per the OpenEXR file-format specification ("The OpenEXR File Layout")."""
import struct

import numpy


def _attribute(name, type_name, payload):
    return name.encode() + b"\0" + type_name.encode() + b"\0" + struct.pack("<i", len(payload)) + payload


def write_exr(path, image):
    """Writes `image` (height x width x 4 float array, RGBA, top row first) to `path`."""
    image = numpy.ascontiguousarray(image, dtype=numpy.float32)
    height, width, channels = image.shape
    assert channels == 4, "RGBA expected"
    names = ["A", "B", "G", "R"]  # the file stores channels in alphabetical order
    index = {"R": 0, "G": 1, "B": 2, "A": 3}
    FLOAT = 2
    channel_list = b"".join(n.encode() + b"\0" + struct.pack("<iB3xii", FLOAT, 0, 1, 1) for n in names) + b"\0"
    box = struct.pack("<iiii", 0, 0, width - 1, height - 1)
    header = b"".join([
        _attribute("channels", "chlist", channel_list),
        _attribute("compression", "compression", b"\0"),
        _attribute("dataWindow", "box2i", box),
        _attribute("displayWindow", "box2i", box),
        _attribute("lineOrder", "lineOrder", b"\0"),
        _attribute("pixelAspectRatio", "float", struct.pack("<f", 1.0)),
        _attribute("screenWindowCenter", "v2f", struct.pack("<ff", 0.0, 0.0)),
        _attribute("screenWindowWidth", "float", struct.pack("<f", 1.0)),
    ]) + b"\0"
    prefix = struct.pack("<ii", 20000630, 2) + header  # magic number, version 2 (single-part scanline)
    line_bytes = 8 + width * 4 * len(names)
    table_start = len(prefix)
    offsets = [table_start + 8 * height + y * line_bytes for y in range(height)]
    lines = []
    for y in range(height):
        data = b"".join(image[y, :, index[n]].astype("<f4").tobytes() for n in names)
        lines.append(struct.pack("<ii", y, len(data)) + data)
    with open(path, "wb") as f:
        f.write(prefix + struct.pack(f"<{height}Q", *offsets) + b"".join(lines))
