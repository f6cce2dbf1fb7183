#!/usr/bin/env python3
"""Writes the committed fuzzing corpora, so that every byte of them can be reviewed and rebuilt:

  Tests/Fuzz/corpus/scene_importer/        small valid .gltf/.glb files (glTF 2.0 and 1.0), the
                                           importer's seeds
  Tests/Data/gltf/hostile/                 invalid or abusive files and expected.json, which says
                                           what the importer must answer to each (HostileGltfTests)
  Tests/Fuzz/corpus/render_graph/          graph-edit programs for FuzzRenderGraph (its header
                                           describes the format), valid graphs and refused edits
  Tests/Fuzz/corpus/mogwai_command_line/   NUL-separated argument lists for FuzzMogwaiCommandLine
  Tests/Fuzz/corpus/image_decoder/         PNG files of every colour type and a baseline JPEG,
                                           the seeds of FuzzImageDecoder

Run from anywhere: python3 Tests/Fuzz/make_corpora.py. The output is deterministic.
"""
import base64
import json
import math
import os
import struct
import zlib

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
SEEDS = os.path.join(ROOT, "Tests", "Fuzz", "corpus", "scene_importer")
HOSTILE = os.path.join(ROOT, "Tests", "Data", "gltf", "hostile")
RENDER_GRAPH = os.path.join(ROOT, "Tests", "Fuzz", "corpus", "render_graph")
COMMAND_LINE = os.path.join(ROOT, "Tests", "Fuzz", "corpus", "mogwai_command_line")
IMAGE_DECODER = os.path.join(ROOT, "Tests", "Fuzz", "corpus", "image_decoder")

FLOAT, UBYTE, USHORT, UINT = 5126, 5121, 5123, 5125
TRIANGLE = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
QUAD = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 1.0, 0.0), (0.0, 1.0, 0.0)]


class Gltf:
    """One glTF document with a single binary buffer (buffers[0])."""

    def __init__(self):
        self.doc = {"asset": {"version": "2.0"}}
        self.bin = bytearray()

    def view(self, data, stride=0):
        while len(self.bin) % 4:
            self.bin.append(0)
        view = {"buffer": 0, "byteOffset": len(self.bin), "byteLength": len(data)}
        if stride:
            view["byteStride"] = stride
        self.bin += data
        self.doc.setdefault("bufferViews", []).append(view)
        return len(self.doc["bufferViews"]) - 1

    def accessor(self, view, component, count, kind, **extra):
        accessor = {"componentType": component, "count": count, "type": kind, **extra}
        if view is not None:
            accessor["bufferView"] = view
        self.doc.setdefault("accessors", []).append(accessor)
        return len(self.doc["accessors"]) - 1

    def vec3(self, values):
        data = b"".join(struct.pack("<3f", *v) for v in values)
        lo = [min(v[i] for v in values) for i in range(3)]
        hi = [max(v[i] for v in values) for i in range(3)]
        return self.accessor(self.view(data), FLOAT, len(values), "VEC3", min=lo, max=hi)

    def indices(self, values, component=USHORT):
        fmt = {UBYTE: "B", USHORT: "H", UINT: "I"}[component]
        return self.accessor(self.view(struct.pack("<%d%s" % (len(values), fmt), *values)), component, len(values), "SCALAR")

    def mesh(self, attributes, indices=None, **extra):
        primitive = {"attributes": attributes, **extra}
        if indices is not None:
            primitive["indices"] = indices
        self.doc.setdefault("meshes", []).append({"primitives": [primitive]})
        return len(self.doc["meshes"]) - 1

    def node(self, **fields):
        self.doc.setdefault("nodes", []).append(fields)
        return len(self.doc["nodes"]) - 1

    def roots(self, nodes):
        self.doc["scenes"] = [{"nodes": nodes}]
        self.doc["scene"] = 0

    def triangle_scene(self):
        self.mesh({"POSITION": self.vec3(TRIANGLE)}, self.indices([0, 1, 2]))
        self.roots([self.node(mesh=0)])
        return self

    def _buffer(self, uri=None, byte_length=None):
        while len(self.bin) % 4:
            self.bin.append(0)
        buffer = {"byteLength": len(self.bin) if byte_length is None else byte_length}
        if uri is not None:
            buffer["uri"] = uri
        return buffer

    def gltf_text(self, byte_length=None):
        doc = dict(self.doc)
        if self.bin:
            while len(self.bin) % 4:
                self.bin.append(0)
            uri = "data:application/octet-stream;base64," + base64.b64encode(bytes(self.bin)).decode()
            doc["buffers"] = [self._buffer(uri, byte_length)]
        return json.dumps(doc, separators=(",", ":")).encode()

    def gltf_with_bin(self, bin_name):
        doc = dict(self.doc)
        doc["buffers"] = [self._buffer(bin_name)]
        return json.dumps(doc, separators=(",", ":")).encode(), bytes(self.bin)

    def glb(self, byte_length=None, bin_chunk=None):
        doc = dict(self.doc)
        doc["buffers"] = [self._buffer(None, byte_length)]
        return glb_container(json.dumps(doc, separators=(",", ":")).encode(),
                             bytes(self.bin) if bin_chunk is None else bin_chunk)


def glb_container(json_bytes, bin_bytes, json_length=None, total_length=None):
    """§4.4: 12-byte header, a JSON chunk padded with spaces, a BIN chunk padded with zeros."""
    json_bytes += b" " * (-len(json_bytes) % 4)
    chunks = struct.pack("<I4s", len(json_bytes) if json_length is None else json_length, b"JSON") + json_bytes
    if bin_bytes is not None:
        bin_bytes += b"\0" * (-len(bin_bytes) % 4)
        chunks += struct.pack("<I4s", len(bin_bytes), b"BIN\0") + bin_bytes
    length = 12 + len(chunks) if total_length is None else total_length
    return struct.pack("<4sII", b"glTF", 2, length) + chunks


def write(directory, name, data):
    with open(os.path.join(directory, name), "wb") as f:
        f.write(data)


# ---- Seeds: valid files covering the importer's main paths -------------------------------------

def seeds():
    os.makedirs(SEEDS, exist_ok=True)

    g = Gltf()  # non-indexed triangle
    g.mesh({"POSITION": g.vec3(TRIANGLE)})
    g.roots([g.node(mesh=0)])
    write(SEEDS, "triangle_non_indexed.gltf", g.gltf_text())

    g = Gltf()  # indexed quad with normals and a material
    normals = g.vec3([(0.0, 0.0, 1.0)] * 4)
    g.doc["materials"] = [{"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.2, 0.2, 1], "metallicFactor": 0,
                                                    "roughnessFactor": 0.5}}]
    g.mesh({"POSITION": g.vec3(QUAD), "NORMAL": normals}, g.indices([0, 1, 2, 0, 2, 3]), material=0)
    g.roots([g.node(mesh=0)])
    write(SEEDS, "quad_indexed_normals.gltf", g.gltf_text())

    g = Gltf()  # lights, a camera, TRS and matrix nodes, a parent with children
    g.mesh({"POSITION": g.vec3(QUAD)}, g.indices([0, 1, 2, 0, 2, 3], UBYTE))
    g.doc["extensionsUsed"] = ["KHR_lights_punctual"]
    g.doc["extensions"] = {"KHR_lights_punctual": {"lights": [
        {"type": "point", "color": [1, 0.9, 0.8], "intensity": 20, "range": 10},
        {"type": "spot", "intensity": 50, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.6}},
        {"type": "directional", "intensity": 3}]}}
    g.doc["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.01, "zfar": 100,
                                                               "aspectRatio": 1.5}}]
    lights = [g.node(translation=[0, 2, 0], extensions={"KHR_lights_punctual": {"light": i}}) for i in range(3)]
    camera = g.node(camera=0, translation=[0, 0.5, 3])
    trs = g.node(mesh=0, translation=[1, 0, 0], rotation=[0, 0.7071068, 0, 0.7071068], scale=[2, 2, 2])
    matrix = g.node(mesh=0, matrix=[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 1])
    g.roots([g.node(children=lights + [camera, trs, matrix])])
    write(SEEDS, "lights_camera_trs_matrix.gltf", g.gltf_text())

    g = Gltf()  # binary container with 32-bit indices
    g.mesh({"POSITION": g.vec3(QUAD)}, g.indices([0, 1, 2, 2, 3, 0], UINT))
    g.roots([g.node(mesh=0)])
    write(SEEDS, "quad.glb", g.glb())

    g = Gltf().triangle_scene()  # buffer in a file beside the .gltf (the fuzzer's baseDir)
    text, data = g.gltf_with_bin("external_buffer.bin")
    write(SEEDS, "external_buffer.gltf", text)
    write(SEEDS, "external_buffer.bin", data)

    g = Gltf()  # strip, fan, a sparse accessor, interleaved attributes, unmodelled features
    strip = g.vec3([(0, 0, 0), (1, 0, 0), (0, 1, 0), (1, 1, 0), (0, 2, 0)])
    interleaved = b"".join(struct.pack("<3f3f", *p, 0.0, 0.0, 1.0) for p in QUAD)
    view = g.view(interleaved, stride=24)
    positions = g.accessor(view, FLOAT, 4, "VEC3", min=[0, 0, 0], max=[1, 1, 0])
    normals = g.accessor(view, FLOAT, 4, "VEC3", byteOffset=12)
    sparse_indices = g.view(struct.pack("<2H", 1, 3))
    sparse_values = g.view(struct.pack("<6f", 2, 0, 0, 0, 2, 0))
    sparse = g.accessor(view, FLOAT, 4, "VEC3", sparse={
        "count": 2, "indices": {"bufferView": sparse_indices, "componentType": USHORT},
        "values": {"bufferView": sparse_values}})
    zero_based = g.accessor(None, FLOAT, 4, "VEC3", sparse={
        "count": 2, "indices": {"bufferView": sparse_indices, "componentType": USHORT},
        "values": {"bufferView": sparse_values}})
    g.doc["materials"] = [{"emissiveFactor": [1, 1, 1], "alphaMode": "BLEND",
                           "pbrMetallicRoughness": {"baseColorTexture": {"index": 0}},
                           "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4}}}]
    g.doc["extensionsUsed"] = ["KHR_materials_emissive_strength", "EXT_example_unknown"]
    g.doc["meshes"] = [{"name": "shapes", "primitives": [
        {"attributes": {"POSITION": strip}, "mode": 5},
        {"attributes": {"POSITION": strip}, "mode": 6, "material": 0},
        {"attributes": {"POSITION": positions, "NORMAL": normals, "COLOR_0": normals}, "indices": g.indices([0, 1, 2])},
        {"attributes": {"POSITION": sparse}, "indices": g.indices([0, 1, 2, 0, 2, 3])},
        {"attributes": {"POSITION": zero_based}, "indices": g.indices([0, 1, 3])},
        {"attributes": {"POSITION": strip}, "mode": 1}]}]
    g.doc["cameras"] = [{"type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1, "znear": 0.1, "zfar": 10}}]
    g.roots([g.node(mesh=0, camera=0)])
    write(SEEDS, "strip_fan_sparse_interleaved.gltf", g.gltf_text())

    # glTF 1.0, which the importer rewrites as glTF 2.0: as JSON with a texture and both material
    # forms, and as a GLB 1.0 (KHR_binary_glTF).
    doc, body = gltf1_textured_triangle()
    doc["buffers"]["data"]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(body).decode()
    write(SEEDS, "gltf1_textured.gltf", json.dumps(doc, separators=(",", ":")).encode())
    write(SEEDS, "gltf1_binary.glb", gltf1_glb(*gltf1_textured_triangle()))


def gltf1_textured_triangle():
    """A glTF 1.0 document (collections keyed by ID, the stride on the accessor): a textured
    triangle under a technique material and a KHR_materials_common one, a node with two meshes."""
    vertices = b"".join(struct.pack("<5f", *p, u, v) for p, (u, v) in zip(TRIANGLE, [(0, 1), (1, 1), (0, 0)]))
    body = vertices + struct.pack("<3H", 0, 1, 2)
    image = png(2, 2, 2, 8, [[255, 0, 0, 0, 255, 0], [0, 0, 255, 255, 255, 255]])
    primitive = {"attributes": {"POSITION": "position", "TEXCOORD_0": "uv"}, "indices": "index"}
    doc = {
        "asset": {"version": "1.0"},
        "buffers": {"data": {"byteLength": len(body), "type": "arraybuffer"}},
        "bufferViews": {"vertices": {"buffer": "data", "byteOffset": 0, "byteLength": len(vertices), "target": 34962},
                        "indices": {"buffer": "data", "byteOffset": len(vertices), "byteLength": 6, "target": 34963}},
        "accessors": {
            "position": {"bufferView": "vertices", "byteOffset": 0, "byteStride": 20, "componentType": FLOAT,
                         "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
            "uv": {"bufferView": "vertices", "byteOffset": 12, "byteStride": 20, "componentType": FLOAT, "count": 3,
                   "type": "VEC2"},
            "index": {"bufferView": "indices", "byteOffset": 0, "componentType": USHORT, "count": 3, "type": "SCALAR"}},
        "images": {"leaf": {"uri": "data:image/png;base64," + base64.b64encode(image).decode()}},
        "samplers": {"s": {"magFilter": 9729, "minFilter": 9987, "wrapS": 10497, "wrapT": 33071}},
        "textures": {"t": {"source": "leaf", "sampler": "s", "format": 6408, "target": 3553}},
        "techniques": {"blinn": {"parameters": {"diffuse": {"type": 35678}, "shininess": {"type": 5126, "value": 64}}}},
        "materials": {
            "textured": {"technique": "blinn", "values": {"diffuse": "t", "emission": [0.5, 0.5, 0.5, 1]}},
            "common": {"extensions": {"KHR_materials_common": {"technique": "PHONG", "doubleSided": True,
                                                                "values": {"diffuse": [0.2, 0.4, 0.6, 1],
                                                                           "shininess": 16, "emission": [3, 0, 0, 1]}}}}},
        "meshes": {"a": {"primitives": [dict(primitive, material="textured")]},
                   "b": {"primitives": [dict(primitive, material="common")]}},
        "cameras": {"c": {"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1, "zfar": 100}}},
        "nodes": {"root": {"meshes": ["a", "b"], "children": ["eye"]},
                  "eye": {"camera": "c", "translation": [0, 0, 3]}},
        "scenes": {"main": {"nodes": ["root"]}},
        "scene": "main",
        "extensionsUsed": ["KHR_materials_common"],
    }
    return doc, body


def gltf1_glb(doc, body, total_length=None):
    """GLB 1.0 (KHR_binary_glTF): magic, version 1, length, contentLength, contentFormat 0, the
    JSON content, the binary body that the buffer 'binary_glTF' names."""
    doc = dict(doc)
    doc["buffers"] = {"binary_glTF": {"byteLength": len(body), "uri": "data:,"}}
    doc["bufferViews"] = {k: dict(v, buffer="binary_glTF") for k, v in doc["bufferViews"].items()}
    doc["extensionsUsed"] = doc.get("extensionsUsed", []) + ["KHR_binary_glTF"]
    content = json.dumps(doc, separators=(",", ":")).encode()
    length = 20 + len(content) + len(body) if total_length is None else total_length
    return struct.pack("<4sIIII", b"glTF", 1, length, len(content), 0) + content + body


# ---- Hostile files and what each must produce ---------------------------------------------------

def hostile():
    os.makedirs(HOSTILE, exist_ok=True)
    expected = {}

    def error(name, data, *substrings):
        write(HOSTILE, name, data)
        expected[name] = {"error": [name] + list(substrings)}

    def loads_with_warning(name, data, *substrings):
        write(HOSTILE, name, data)
        expected[name] = {"warning": [name] + list(substrings)}

    error("empty.gltf", b"", "the file is empty")
    error("not_json.gltf", b"This is not JSON at all, just a sentence.\n", "tinygltf could not load the file")

    glb = Gltf().triangle_scene().glb()
    error("truncated.glb", glb[:len(glb) - 30], "tinygltf")
    error("glb_header_only.glb", glb[:10], "tinygltf")
    doc = json.dumps(Gltf().triangle_scene().doc).encode()
    error("glb_json_chunk_too_long.glb", glb_container(doc, None, json_length=1 << 30), "tinygltf")
    error("glb_total_length_too_long.glb", glb_container(doc, None, total_length=0xFFFFFFF0), "tinygltf")
    error("glb_bin_shorter_than_buffer.glb", Gltf().triangle_scene().glb(byte_length=4096),
          "buffers[0].byteLength", "expected byteLength <= the BIN chunk size")

    doc, body = gltf1_textured_triangle()
    error("gltf1_truncated.glb", gltf1_glb(doc, body, total_length=20 + 4096), "a glTF 1.0 binary whose header says 4116 bytes",
          "expected the whole file (truncated?)")
    doc["buffers"]["data"]["uri"] = "data:application/octet-stream;base64," + base64.b64encode(body).decode()
    doc["meshes"]["a"]["primitives"][0]["material"] = "missing"
    error("gltf1_missing_id.gltf", json.dumps(doc).encode(),
          'meshes["a"].primitives[0].material: \'missing\' is not an ID in materials')

    g = Gltf().triangle_scene()
    g.doc["accessors"][0]["count"] = 1 << 40
    error("accessor_count_2pow40.gltf", g.gltf_text(), "accessors[0]", "count 1099511627776", "expected at most 4294967295")

    g = Gltf().triangle_scene()
    g.doc["accessors"][0]["count"] = 0xFFFFFFFF
    g.doc["bufferViews"][0]["byteStride"] = 252
    error("accessor_stride_times_count_overruns.gltf", g.gltf_text(), "accessors[0]",
          "meshes[0].primitives[0].attributes.POSITION", "expected the accessor to fit in its bufferView")

    g = Gltf().triangle_scene()
    g.doc["accessors"][0]["byteOffset"] = -4
    error("accessor_negative_byte_offset.gltf", g.gltf_text(), "accessors[0].byteOffset", "-4",
          "expected an integer >= 0")

    g = Gltf().triangle_scene()
    g.doc["bufferViews"][0]["byteStride"] = 12.5
    error("buffer_view_fractional_stride.gltf", g.gltf_text(), "bufferViews[0].byteStride", "12.5",
          "expected an integer >= 0")

    g = Gltf().triangle_scene()
    g.doc["accessors"][0]["byteOffset"] = 18446744073709551600
    error("accessor_byte_offset_near_2pow64.gltf", g.gltf_text(), "accessors[0]", "expected the accessor to fit")

    g = Gltf().triangle_scene()
    g.doc["bufferViews"][0]["byteOffset"] = 0xFFFFFFFFFFFFFFF0
    error("buffer_view_offset_wraps.gltf", g.gltf_text(), "bufferViews[0]", "overruns buffers[0]",
          "expected the bufferView to fit in its buffer")

    g = Gltf().triangle_scene()
    g.doc["bufferViews"][0]["byteStride"] = 8
    error("byte_stride_smaller_than_element.gltf", g.gltf_text(), "bufferViews[0]", "byteStride 8",
          "expected byteStride >= the element size")

    g = Gltf()
    g.mesh({"POSITION": g.vec3(TRIANGLE)}, g.indices([0, 1, 70000 % 65536 + 3]))
    g.roots([g.node(mesh=0)])
    error("index_out_of_range.gltf", g.gltf_text(), "meshes[0].primitives[0].indices",
          "element 2 of accessors[1] is 4467", "expected an index < 3")

    g = Gltf()
    nan = struct.unpack("<f", b"\x00\x00\xc0\x7f")[0]
    g.mesh({"POSITION": g.accessor(g.view(struct.pack("<9f", 0, 0, 0, nan, 0, 0, 0, 1, 0)), FLOAT, 3, "VEC3")})
    g.roots([g.node(mesh=0)])
    error("nan_position.glb", g.glb(), "meshes[0].primitives[0].attributes.POSITION", "element 1 of accessors[0]",
          "expected finite positions")

    g = Gltf()
    g.mesh({"POSITION": g.vec3(TRIANGLE)}, g.indices([0, 1, 2]))
    depth = 10000
    for i in range(depth):
        g.node(children=[i + 1]) if i + 1 < depth else g.node(mesh=0, translation=[0, 0, 0.001])
    g.roots([0])
    write(HOSTILE, "deep_node_chain.gltf", g.gltf_text())
    expected["deep_node_chain.gltf"] = {"loads": {"meshes": 1, "instances": 1}}

    nested = 100000
    text = b'{"asset":{"version":"2.0","extras":' + b"[" * nested + b"]" * nested + b"}}"
    error("deeply_nested_json.gltf", text, "JSON nesting deeper than 128 levels", "expected at most 128")

    g = Gltf().triangle_scene()
    g.node(children=[2])
    g.node(children=[1])
    error("node_cycle.gltf", g.gltf_text(), "nodes[1]", "is its own ancestor (through nodes[2])", "expected a tree")

    g = Gltf().triangle_scene()
    del g.doc["scenes"]
    error("scene_without_scenes.gltf", g.gltf_text(), "scene: 0", "the file has no scenes",
          "expected \"scene\" only beside a non-empty \"scenes\" array")

    g = Gltf().triangle_scene()
    g.doc["nodes"][0]["children"] = [g.node(mesh=0)]
    g.doc["scenes"][0]["nodes"] = [0, 1]
    error("scene_lists_child_node.gltf", g.gltf_text(), "scenes[0].nodes[1]", "nodes[1] is a child of nodes[0]",
          "expected a root node")

    g = Gltf().triangle_scene()
    g.doc["nodes"][0]["children"] = [0]
    error("node_own_child.gltf", g.gltf_text(), "nodes[0].children[0]", "nodes[0] is its own child")

    g = Gltf().triangle_scene()
    text, _ = g.gltf_with_bin("does_not_exist.bin")
    error("missing_buffer_file.gltf", text, "buffers[0].uri", "'does_not_exist.bin' not found",
          "expected a file of byteLength 44 bytes")

    g = Gltf().triangle_scene()
    text, _ = g.gltf_with_bin(".")
    error("buffer_uri_is_directory.gltf", text, "buffers[0].uri", "'.'", "expected a file of byteLength 44 bytes")

    g = Gltf().triangle_scene()
    doc = json.loads(g.gltf_text())
    doc["buffers"][0]["uri"] = "data:application/octet-stream;base64,!!!!not*base64@@@@" + "A" * 40
    error("data_uri_bad_base64.gltf", json.dumps(doc).encode(), "buffers[0].uri", "character 0 of the base64 data",
          "is not base64")

    g = Gltf()
    positions = g.vec3(TRIANGLE)
    sparse_indices = g.view(struct.pack("<2H", 1, 9))
    sparse_values = g.view(struct.pack("<6f", 2, 0, 0, 0, 2, 0))
    g.doc["accessors"][positions]["sparse"] = {
        "count": 2, "indices": {"bufferView": sparse_indices, "componentType": USHORT},
        "values": {"bufferView": sparse_values}}
    g.mesh({"POSITION": positions})
    g.roots([g.node(mesh=0)])
    error("sparse_index_out_of_range.gltf", g.gltf_text(), "accessors[0].sparse.indices", "element 1 is 9",
          "expected strictly increasing indices < 3")

    g = Gltf()
    positions = g.vec3(TRIANGLE)
    g.mesh({"POSITION": positions}, g.accessor(g.view(struct.pack("<3f", 0, 1, 2)), FLOAT, 3, "SCALAR"))
    g.roots([g.node(mesh=0)])
    error("indices_float_component_type.gltf", g.gltf_text(), "accessors[1]", "componentType FLOAT (5126)",
          "meshes[0].primitives[0].indices")

    g = Gltf()
    g.mesh({"POSITION": g.vec3(TRIANGLE)}, material=7)
    g.roots([g.node(mesh=0)])
    error("material_index_out_of_range.gltf", g.gltf_text(), "meshes[0].primitives[0].material", "7",
          "expected a material index < 0")

    g = Gltf().triangle_scene()
    g.doc["cameras"] = [{"type": "perspective", "perspective": {"yfov": 0, "znear": 0.1}}]
    g.doc["nodes"][0]["camera"] = 0
    error("camera_zero_yfov.gltf", g.gltf_text(), "cameras[0].perspective.yfov", "expected radians in (0, π)")

    g = Gltf().triangle_scene()
    g.doc["extensionsUsed"] = ["KHR_draco_mesh_compression"]
    g.doc["extensionsRequired"] = ["KHR_draco_mesh_compression"]
    error("unknown_required_extension.gltf", g.gltf_text(), "extensionsRequired[0]", "'KHR_draco_mesh_compression'",
          "is required to read this asset but is not supported")

    g = Gltf().triangle_scene()
    g.doc["extensionsUsed"] = ["EXT_example_unknown"]
    loads_with_warning("unknown_used_extension.gltf", g.gltf_text(), "extension EXT_example_unknown is not modelled",
                       "extensionsUsed[0]")

    g = Gltf()  # four billion zero vertices from a 300-byte file
    g.mesh({"POSITION": g.accessor(None, FLOAT, 0xFFFFFFFF, "VEC3")})
    g.roots([g.node(mesh=0)])
    error("zero_filled_accessor_bomb.gltf", g.gltf_text(), "accessors[0]", "no bufferView",
          "zero-filled", "expected at most 16777216")

    g = Gltf().triangle_scene()
    g.doc["asset"]["version"] = "3.0"
    error("asset_version_3.gltf", g.gltf_text(), "asset.version", "'3.0'; expected 2.x")

    with open(os.path.join(HOSTILE, "expected.json"), "w") as f:
        json.dump(expected, f, indent=2, sort_keys=True, ensure_ascii=False)
        f.write("\n")


# ---- Render-graph edit programs ------------------------------------------------------------------

def channel_pass(name, **channels):
    """A `pass` line creating a ChannelPass with the given properties (inputs=[...], ...)."""
    return "pass %s ChannelPass %s" % (name, json.dumps(channels, separators=(",", ":")))


def render_graphs():
    programs = {
        # Valid graphs: every field kind, both pass types, in-place chains, execution edges, culling.
        "chain_execute.txt": [
            channel_pass("GBuffer", outputs=["color", "depth"], internals=["scratch"]),
            channel_pass("Shade", inputs=["color"], optionalInputs=["depth", "motion"], outputs=["out"]),
            "pass Copy CopyPass {}",
            "edge GBuffer.color Shade.color", "edge GBuffer.depth Shade.depth", "edge Shade.out Copy.src",
            "output Copy.dst", "output GBuffer.depth", "compile", "execute", "execute"],
        "in_place_chain.txt": [
            channel_pass("A", outputs=["x"]),
            channel_pass("B", inputOutputs=["x"]), channel_pass("C", inputOutputs=["x"], clearValue=0.5),
            "edge A.x B.x", "edge B.x C.x", "output C.x", "execute"],
        "execution_edges_and_culling.txt": [
            channel_pass("First", outputs=["a"]), channel_pass("Second", outputs=["b"]),
            channel_pass("Unused", outputs=["c"]),
            "edge First Second", "output Second.b", "resize 16 9", "compile", "execute"],
        "formats_and_recompile.txt": [
            channel_pass("Ids", outputs=["id"], format="R32Uint", clearValue=7, requestRecompileAtFrame=1),
            channel_pass("Half", outputs=["h"], format="RGBA16Float"),
            channel_pass("Rgba8", outputs=["c"], format="RGBA8Unorm"),
            "output Ids.id", "output Half.h", "output Rgba8.c", "execute", "execute", "execute"],
        "edit_after_compile.txt": [
            channel_pass("A", outputs=["x"]), channel_pass("B", inputs=["x"], outputs=["y"]),
            "edge A.x B.x", "output B.y", "execute", "removeEdge A.x B.x", "compile",
            "edge A.x B.x", "unmark B.y", "output A.x", "removePass B", "execute", "resize 32 32", "execute"],
        # Refused edits: each line must fail with a message and leave the graph usable.
        "refused_edits.txt": [
            channel_pass("A", outputs=["x"]), channel_pass("A", outputs=["y"]),
            "pass a.b ChannelPass {}", "pass Bad NoSuchPass {}", "pass Bad ../plugins/VisCache {}",
            "pass Bad ChannelPass [1,2]", channel_pass("Dup", outputs=["x", "x"]),
            channel_pass("Dot", outputs=["a.b"]), channel_pass("Empty", outputs=[""]),
            channel_pass("B", inputs=["x"], outputs=["y"]), channel_pass("C", inputs=["x", "z"]),
            "edge A.x B.nope", "edge A.nope B.x", "edge B.x A.x", "edge A.x B", "edge A.x.y B.x",
            "edge A.x B.x", "edge A.x B.x", "edge B.y C.x", "edge C B", "edge B A", "edge A A",
            "output A", "output A.nope", "output B.x", "output Missing.x", "unmark A.x",
            "removeEdge A.x C.x", "removeEdge A B", "removePass Missing",
            "compile", "output C.x", "compile", "execute"],
        "cycles.txt": [
            channel_pass("A", inputs=["in"], outputs=["out"]), channel_pass("B", inputs=["in"], outputs=["out"]),
            channel_pass("C", inputs=["in"], outputs=["out"]),
            "edge A.out B.in", "edge B.out C.in", "edge C.out A.in", "edge C A", "output C.out", "compile"],
        "unconnected_and_mismatched.txt": [
            channel_pass("A", outputs=["x"], format="RGBA16Float"), channel_pass("B", inputs=["x"], outputs=["y"]),
            "pass Copy CopyPass {\"unknown\":1}",
            "edge A.x B.x", "output B.y", "compile", "edge A.x Copy.src", "output Copy.dst", "compile",
            "resize 0 8", "execute"],
        "properties_of_the_wrong_type.txt": [
            "pass A ChannelPass {\"outputs\":\"x\"}", "pass B ChannelPass {\"outputs\":[1]}",
            "pass C ChannelPass {\"format\":\"RGB9E5\"}", "pass D ChannelPass {\"clearValue\":\"one\"}",
            "pass E ChannelPass {\"requestRecompileAtFrame\":1e30}", "pass F ChannelPass {\"clearValue\":1e300}",
            "pass G ChannelPass {\"requestRecompileAtFrame\":-9223372036854775809}", "pass H ChannelPass null",
            "pass I ChannelPass {\"outputs\":[\"x\"],\"requestRecompileAtFrame\":0.5}"],
    }
    os.makedirs(RENDER_GRAPH, exist_ok=True)
    for name, lines in programs.items():
        write(RENDER_GRAPH, name, ("\n".join(lines) + "\n").encode())


# ---- Runner command lines ----------------------------------------------------------------------

# ---- Images: PNG and JPEG seeds for FuzzImageDecoder (and one textured glTF) -------------------

def png(width, height, colour_type, bit_depth, rows, palette=None):
    """A PNG (no interlace) from `rows`: each the raw scanline bytes for the colour type and bit
    depth, written with filter type 0."""
    def chunk(kind, payload):
        return struct.pack(">I", len(payload)) + kind + payload + struct.pack(">I", zlib.crc32(kind + payload) & 0xffffffff)
    out = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0))
    if palette:
        out += chunk(b"PLTE", bytes(c for rgb in palette for c in rgb))
    raw = b"".join(b"\x00" + bytes(row) for row in rows)
    return out + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")


def jpeg_grey_8x8(level):
    """A baseline JPEG (ITU T.81) of one 8 × 8 block of uniform grey `level`: quantization 1,
    a DC Huffman table with the one symbol it needs and an AC table with EOB alone. The block's
    DC coefficient is 8 · (level − 128)."""
    dc = 8 * (level - 128)
    category = abs(dc).bit_length()
    magnitude = dc if dc >= 0 else dc + (1 << category) - 1
    bits = "0" + (format(magnitude, "0%db" % category) if category else "") + "0"  # DC code, value, EOB
    bits += "1" * (-len(bits) % 8)
    scan = bytearray(int(bits[i:i + 8], 2) for i in range(0, len(bits), 8))
    scan = scan.replace(b"\xff", b"\xff\x00")

    def segment(marker, payload):
        return bytes([0xff, marker]) + struct.pack(">H", len(payload) + 2) + payload
    counts = bytes([1] + [0] * 15)  # one code of length 1
    return (b"\xff\xd8" + segment(0xdb, b"\x00" + bytes([1] * 64)) +
            segment(0xc0, bytes([8, 0, 8, 0, 8, 1, 1, 0x11, 0])) +
            segment(0xc4, b"\x00" + counts + bytes([category])) + segment(0xc4, b"\x10" + counts + b"\x00") +
            segment(0xda, bytes([1, 1, 0x00, 0, 63, 0])) + bytes(scan) + b"\xff\xd9")


def images():
    os.makedirs(IMAGE_DECODER, exist_ok=True)
    write(IMAGE_DECODER, "rgba_4x4.png", png(4, 4, 6, 8, [[(17 * (x + 4 * y) + 60 * c) % 256 for x in range(4) for c in range(4)]
                                                          for y in range(4)]))
    write(IMAGE_DECODER, "grey_3x2.png", png(3, 2, 0, 8, [[40 * x + 100 * y for x in range(3)] for y in range(2)]))
    write(IMAGE_DECODER, "grey_alpha_2x2.png", png(2, 2, 4, 8, [[90, 255, 30, 0], [200, 128, 10, 64]]))
    write(IMAGE_DECODER, "rgb16_2x1.png", png(2, 1, 2, 16, [[0x12, 0x34, 0xff, 0xff, 0x00, 0x01, 0x80, 0x00, 0x7f, 0xff, 0x00, 0x00]]))
    write(IMAGE_DECODER, "palette4_4x2.png", png(4, 2, 3, 4, [[0x01, 0x23], [0x32, 0x10]],
                                                  palette=[(0, 0, 0), (255, 0, 0), (0, 255, 0), (0, 0, 255)]))
    write(IMAGE_DECODER, "grey_1bit_8x1.png", png(8, 1, 0, 1, [[0b10110010]]))
    write(IMAGE_DECODER, "grey_8x8.jpg", jpeg_grey_8x8(144))
    write(IMAGE_DECODER, "dark_8x8.jpg", jpeg_grey_8x8(100))
    # A Huffman table of 2 × 255 codes (T.81 allows 256): the decoder must refuse it before
    # stb_image builds it (FuzzImageDecoder's first finding, an out-of-bounds write there).
    good = jpeg_grey_8x8(144)
    dht = good.index(b"\xff\xc4")
    write(IMAGE_DECODER, "huffman_table_overflow.jpg",
          good[:dht] + b"\xff\xc4" + struct.pack(">H", 2 + 17 + 510) + b"\x00" + bytes([255, 255] + [0] * 14) +
          bytes(510) + good[dht:])

    # The importer reaches the decoder through a material: a textured, alpha-masked quad whose
    # PNG is a data URI, with a sampler and KHR_texture_transform.
    g = Gltf()
    uv = g.view(struct.pack("<8f", 0, 1, 1, 1, 1, 0, 0, 0))
    g.mesh({"POSITION": g.vec3(QUAD), "TEXCOORD_0": g.accessor(uv, FLOAT, 4, "VEC2")}, g.indices([0, 1, 2, 0, 2, 3]),
           material=0)
    g.roots([g.node(mesh=0)])
    g.doc["materials"] = [{"alphaMode": "MASK", "alphaCutoff": 0.4, "pbrMetallicRoughness": {
        "baseColorTexture": {"index": 0, "extensions": {"KHR_texture_transform": {"offset": [0.5, 0], "rotation": 0.3,
                                                                                  "scale": [2, 2]}}}},
        "emissiveFactor": [1, 1, 1], "emissiveTexture": {"index": 0}}]
    g.doc["extensionsUsed"] = ["KHR_texture_transform"]
    image = png(2, 2, 6, 8, [[255, 0, 0, 255, 0, 255, 0, 0], [0, 0, 255, 128, 255, 255, 255, 255]])
    g.doc["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(image).decode()}]
    g.doc["samplers"] = [{"magFilter": 9728, "minFilter": 9987, "wrapS": 33648, "wrapT": 33071}]
    g.doc["textures"] = [{"source": 0, "sampler": 0}]
    write(SEEDS, "textured_masked_quad.gltf", g.gltf_text())


def command_lines():
    """Paths name the fuzzer's fixture directory: script.py, graphs/ (with Graph.py), dangling.py
    (a dangling link) and graphs_link (a link to graphs/)."""
    command_lines = {
        "full.args": ["--headless", "-s", "script.py", "-S", "scene.gltf", "--width", "64", "--height=48",
                      "--frames", "16", "--output-dir", "captures", "-v", "2", "--validation"],
        "inline_values.args": ["--script=graphs/Graph.py", "--scene=a=b.gltf", "--frames=0", "--verbosity=0"],
        "help.args": ["--width", "8", "--help", "--bogus"],
        "script_is_directory.args": ["-s", "graphs"],
        "script_dangling_link.args": ["--script", "dangling.py"],
        "script_link_to_directory.args": ["-s", "graphs_link"],
        "script_missing.args": ["-s", "missing.py"],
        "missing_value.args": ["--width"],
        "value_out_of_range.args": ["--frames=99999999999999999999999", "--width", "0"],
        "negative_and_signs.args": ["--height", "-5", "--width", "+64", "--verbosity", " 3"],
        "flag_takes_no_value.args": ["--headless=yes"],
        "empty_output_dir.args": ["--output-dir="],
        "unknown_argument.args": ["-x"],
    }
    os.makedirs(COMMAND_LINE, exist_ok=True)
    for name, args in command_lines.items():
        write(COMMAND_LINE, name, b"\0".join(arg.encode() for arg in args))


if __name__ == "__main__":
    seeds()
    hostile()
    render_graphs()
    command_lines()
    images()
