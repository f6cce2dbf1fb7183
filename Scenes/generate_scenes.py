#!/usr/bin/python3
"""Writes the small committed glTF 2.0 scenes of this folder, each a named hard case.

Standard library only. A scene's single buffer is embedded as a base64 data URI while it is
small, and written beside the .gltf as <Scene>.bin once it is not (base64 costs a third more
bytes and every loader must decode it). Run from anywhere:

    /usr/bin/python3 Scenes/generate_scenes.py              # all scenes
    /usr/bin/python3 Scenes/generate_scenes.py CornellBox   # only the named ones
    /usr/bin/python3 Scenes/generate_scenes.py --scale 0.01 --output-dir /tmp/small City
    /usr/bin/python3 Scenes/generate_scenes.py --hard --output-dir results/scenes/hard  # not committed

--scale writes a copy whose lengths are all multiplied by the factor (positions, translations,
light ranges, camera clip planes, animated translations) and whose point and spot intensities
are multiplied by its square, so every pixel keeps its radiance: a scale-invariant renderer
gives the same image. Scaled copies are for tests and are not committed.

Output is deterministic: fixed seeds, float32 binary data, numbers in the JSON written with a
fixed number of significant digits, so regenerating gives byte-identical files.

Units are metres; point and spot intensities are candela, directional ones lux
(KHR_lights_punctual).
"""
import argparse
import array
import base64
import json
import math
import os
import random
import struct
import sys
import zlib

SCENE_DIR = os.path.dirname(os.path.abspath(__file__))

# glTF 2.0 constants (§3.6.2.2 and §3.7.2.1 of the specification).
FLOAT = 5126
UNSIGNED_SHORT = 5123
UNSIGNED_INT = 5125
# §3.7.2.1: an index accessor must not contain its type's largest value (primitive restart),
# so a 16-bit index buffer addresses at most 65535 vertices.
MAX_UNSIGNED_SHORT_VERTICES = 65535
ARRAY_BUFFER = 34962
ELEMENT_ARRAY_BUFFER = 34963
TRIANGLES = 4


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def normalize(v):
    length = math.sqrt(sum(c * c for c in v))
    return [c / length for c in v]


def quaternion_from_axes(right, up, back):
    """Unit quaternion [x, y, z, w] of the rotation whose matrix columns are right, up, back."""
    m00, m01, m02 = right[0], up[0], back[0]
    m10, m11, m12 = right[1], up[1], back[1]
    m20, m21, m22 = right[2], up[2], back[2]
    trace = m00 + m11 + m22
    if trace > 0:
        s = 0.5 / math.sqrt(trace + 1.0)
        q = [(m21 - m12) * s, (m02 - m20) * s, (m10 - m01) * s, 0.25 / s]
    elif m00 > m11 and m00 > m22:
        s = 2.0 * math.sqrt(1.0 + m00 - m11 - m22)
        q = [0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s]
    elif m11 > m22:
        s = 2.0 * math.sqrt(1.0 + m11 - m00 - m22)
        q = [(m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m22 - m00 - m11)
        q = [(m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s]
    return normalize(q)


def quaternion_about_y(angle):
    return [0.0, math.sin(0.5 * angle), 0.0, math.cos(0.5 * angle)]


def quaternion_about_x(angle):
    return [math.sin(0.5 * angle), 0.0, 0.0, math.cos(0.5 * angle)]


def quaternion_about_z(angle):
    return [0.0, 0.0, math.sin(0.5 * angle), math.cos(0.5 * angle)]


def quaternion_looking(direction, up=(0.0, 1.0, 0.0)):
    """Rotation that turns the local -Z axis (where glTF cameras and lights point, §3.10.1 and
    KHR_lights_punctual) toward `direction`; `up` picks the roll and is replaced by +Z when it
    is parallel to the direction (a light pointing straight down)."""
    back = normalize([-c for c in direction])
    if abs(sum(u * b for u, b in zip(up, back))) > 0.999:
        up = (0.0, 0.0, -1.0)
    right = normalize(cross(up, back))
    return quaternion_from_axes(right, cross(back, right), back)


def little_endian_bytes(values):
    """The bytes of an array.array as glTF stores them (§3.6.2.1: little endian)."""
    if sys.byteorder == "big":
        values = array.array(values.typecode, values)
        values.byteswap()
    return values.tobytes()


def png_bytes(width, height, rgba_rows):
    """A PNG (8-bit RGBA, no interlace) of `rgba_rows`: `height` rows of width × 4 bytes each.
    Every row uses filter 0 and zlib runs at level 9, so the bytes depend on the texels alone."""
    def chunk(kind, payload):
        return struct.pack(">I", len(payload)) + kind + payload + struct.pack(">I", zlib.crc32(kind + payload) & 0xffffffff)
    raw = b"".join(b"\x00" + bytes(row) for row in rgba_rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def tidy(value):
    """JSON numbers with 7 significant digits (float32 precision): short, stable text."""
    if isinstance(value, float):
        rounded = float("%.7g" % value)
        return 0.0 if rounded == 0.0 else rounded  # no "-0.0"
    if isinstance(value, list):
        return [tidy(v) for v in value]
    if isinstance(value, dict):
        return {k: tidy(v) for k, v in value.items()}
    return value


def transform_part(part, translation=(0.0, 0.0, 0.0), yaw=0.0, scale=(1.0, 1.0, 1.0)):
    """A (positions, normals, indices) part scaled, turned by `yaw` about +Y and moved: lets a
    scene bake many distinct objects into one primitive (one BLAS) instead of many nodes.
    Normals take the inverse-transpose, which for a rotation times a scale is R·S⁻¹."""
    positions, normals, indices = part
    c, s = math.cos(yaw), math.sin(yaw)

    def rotate(v):
        return [c * v[0] + s * v[2], v[1], -s * v[0] + c * v[2]]

    moved = [[a + b for a, b in zip(rotate([p[i] * scale[i] for i in range(3)]), translation)] for p in positions]
    turned = None
    if normals is not None:
        turned = [rotate(normalize([n[i] / scale[i] for i in range(3)])) for n in normals]
    return moved, turned, indices


class GltfBuilder:
    """Accumulates meshes, materials, nodes, lights and a camera, then writes one .gltf."""

    # Buffers up to this size are embedded as base64; larger ones go to <name>.bin.
    EMBED_LIMIT_BYTES = 256 * 1024

    def __init__(self, name, scale=1.0):
        self.name = name
        self.scale = scale
        self.data = bytearray()
        self.buffer_views = []
        self.accessors = []
        self.meshes = []
        self.materials = []
        self.nodes = []
        self.root_nodes = []
        self.lights = []
        self.cameras = []
        self.animations = []
        self.images = []
        self.textures = []
        self.samplers = []
        self.extensions_used = set()

    # ---- raw data ----------------------------------------------------------------------------

    def _add_buffer_view(self, payload, target=None, byte_stride=None):
        while len(self.data) % 4:  # §3.6.2.4: accessor data aligned to its component size
            self.data.append(0)
        view = {"buffer": 0, "byteOffset": len(self.data), "byteLength": len(payload)}
        if target is not None:  # animation data is no GPU buffer: it has no target (§3.6.1)
            view["target"] = target
        if byte_stride:
            view["byteStride"] = byte_stride
        self.data += payload
        self.buffer_views.append(view)
        return len(self.buffer_views) - 1

    def _add_float_accessor(self, values, accessor_type, target=None):
        """values: a list of numbers (SCALAR) or of equal-length lists (VECn), or a flat
        array('f') of such rows. min and max are taken from the float32 values actually stored,
        as the validator compares them exactly: §3.7.2.1 requires them on POSITION, §3.11 on
        animation inputs."""
        width = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[accessor_type]
        if isinstance(values, array.array):
            flat = values
        else:
            flat = array.array("f", (c for v in values for c in ([v] if width == 1 else v)))
        # An array('f') holds float32: reading it back gives exactly the stored values.
        accessor = {"bufferView": self._add_buffer_view(little_endian_bytes(flat), target), "componentType": FLOAT,
                    "count": len(flat) // width, "type": accessor_type,
                    "min": [min(flat[i::width]) for i in range(width)],
                    "max": [max(flat[i::width]) for i in range(width)]}
        self.accessors.append(accessor)
        return len(self.accessors) - 1

    def _add_vec3_accessor(self, values):
        return self._add_float_accessor(values, "VEC3", ARRAY_BUFFER)

    def _add_index_accessor(self, indices):
        component = UNSIGNED_SHORT if max(indices) < MAX_UNSIGNED_SHORT_VERTICES else UNSIGNED_INT
        payload = little_endian_bytes(array.array("H" if component == UNSIGNED_SHORT else "I", indices))
        self.accessors.append({"bufferView": self._add_buffer_view(payload, ELEMENT_ARRAY_BUFFER),
                               "componentType": component, "count": len(indices), "type": "SCALAR"})
        return len(self.accessors) - 1

    # ---- scene content -----------------------------------------------------------------------

    def add_material(self, name, base_color=(0.8, 0.8, 0.8), metallic=0.0, roughness=0.5,
                     emissive=None, emissive_strength=None):
        material = {"name": name, "pbrMetallicRoughness": {
            "baseColorFactor": list(base_color) + ([1.0] if len(base_color) == 3 else []),
            "metallicFactor": metallic, "roughnessFactor": roughness}}
        if emissive is not None:
            material["emissiveFactor"] = list(emissive)
        if emissive_strength is not None:
            material["extensions"] = {"KHR_materials_emissive_strength": {"emissiveStrength": emissive_strength}}
            self.extensions_used.add("KHR_materials_emissive_strength")
        self.materials.append(material)
        return len(self.materials) - 1

    def add_texture(self, name, png, sampler):
        """A texture of the PNG bytes `png`, stored in a buffer view (§3.8.4, image/png), with
        `sampler` (a glTF sampler object); returns its index."""
        self.images.append({"name": name, "bufferView": self._add_buffer_view(png), "mimeType": "image/png"})
        self.samplers.append(sampler)
        self.textures.append({"name": name, "source": len(self.images) - 1, "sampler": len(self.samplers) - 1})
        return len(self.textures) - 1

    def add_masked_material(self, name, texture, base_color=(1.0, 1.0, 1.0), roughness=0.6, alpha_cutoff=0.5):
        """A two-sided alpha-tested material (§3.9.4 MASK) whose base colour and alpha come from
        `texture` (TEXCOORD_0)."""
        material = {"name": name, "alphaMode": "MASK", "alphaCutoff": alpha_cutoff, "doubleSided": True,
                    "pbrMetallicRoughness": {"baseColorFactor": list(base_color) + [1.0],
                                             "baseColorTexture": {"index": texture},
                                             "metallicFactor": 0.0, "roughnessFactor": roughness}}
        self.materials.append(material)
        return len(self.materials) - 1

    def add_mesh(self, name, primitives):
        """primitives: list of (positions, normals, indices, material), or of (positions,
        normals, indices, material, texcoords) with TEXCOORD_0 as a flat array('f') of u, v
        pairs or a list of [u, v]. normals may be None: §3.7.2.1 then has the client compute
        flat normals, which is exact for geometry whose faces own their vertices and halves the
        vertex data of a large scene."""
        gltf_primitives = []
        for primitive in primitives:
            positions, normals, indices, material = primitive[:4]
            texcoords = primitive[4] if len(primitive) > 4 else None
            if isinstance(positions, array.array):  # flat float32 x, y, z rows (a large scene)
                scaled = positions if self.scale == 1.0 else array.array("f", (c * self.scale for c in positions))
            else:
                scaled = [[c * self.scale for c in p] for p in positions]
            attributes = {"POSITION": self._add_vec3_accessor(scaled)}
            if normals is not None:
                attributes["NORMAL"] = self._add_vec3_accessor(normals)
            if texcoords is not None:
                attributes["TEXCOORD_0"] = self._add_float_accessor(texcoords, "VEC2", ARRAY_BUFFER)
            gltf_primitives.append({"attributes": attributes, "indices": self._add_index_accessor(indices),
                                    "material": material, "mode": TRIANGLES})
        self.meshes.append({"name": name, "primitives": gltf_primitives})
        return len(self.meshes) - 1

    @staticmethod
    def quad(corner, edge_u, edge_v):
        """Geometry of the parallelogram corner + s·u + t·v, facing u × v (counter-clockwise)."""
        normal = normalize(cross(edge_u, edge_v))
        positions = [list(corner),
                     [corner[i] + edge_u[i] for i in range(3)],
                     [corner[i] + edge_u[i] + edge_v[i] for i in range(3)],
                     [corner[i] + edge_v[i] for i in range(3)]]
        return positions, [normal] * 4, [0, 1, 2, 0, 2, 3]

    @staticmethod
    def grid(corner, edge_u, edge_v, count_u, count_v):
        """The parallelogram of quad() split into count_u × count_v cells sharing their
        vertices: a facade with floors and bays, (count_u + 1)(count_v + 1) vertices for
        2·count_u·count_v triangles."""
        normal = normalize(cross(edge_u, edge_v))
        positions = [[corner[i] + edge_u[i] * a / count_u + edge_v[i] * b / count_v for i in range(3)]
                     for b in range(count_v + 1) for a in range(count_u + 1)]
        indices = []
        row = count_u + 1
        for b in range(count_v):
            for a in range(count_u):
                v0 = b * row + a
                indices += [v0, v0 + 1, v0 + row + 1, v0, v0 + row + 1, v0 + row]
        return positions, [normal] * len(positions), indices

    @staticmethod
    def merge(parts):
        """One primitive's geometry from several (positions, normals, indices) parts."""
        positions, normals, indices = [], [], []
        for part_positions, part_normals, part_indices in parts:
            indices += [len(positions) + i for i in part_indices]
            positions += part_positions
            normals += part_normals
        return positions, normals, indices

    def add_quad(self, name, corner, edge_u, edge_v, material):
        return self.add_mesh(name, [self.quad(corner, edge_u, edge_v) + (material,)])

    @classmethod
    def box(cls, size, cells=(1, 1, 1), bottom=True):
        """Geometry of an axis-aligned box centred on the origin with outward faces; each face
        is a grid of `cells` along x, y, z. Without `bottom` the face that rests on the ground
        (never seen, never hit) is left out."""
        hx, hy, hz = (0.5 * s for s in size)
        x, y, z = 2 * hx, 2 * hy, 2 * hz
        nx, ny, nz = cells
        faces = [
            cls.grid([-hx, -hy, hz], [x, 0, 0], [0, y, 0], nx, ny),    # +Z
            cls.grid([hx, -hy, -hz], [-x, 0, 0], [0, y, 0], nx, ny),   # -Z
            cls.grid([hx, -hy, hz], [0, 0, -z], [0, y, 0], nz, ny),    # +X
            cls.grid([-hx, -hy, -hz], [0, 0, z], [0, y, 0], nz, ny),   # -X
            cls.grid([-hx, hy, hz], [x, 0, 0], [0, 0, -z], 1, 1),      # +Y
        ]
        if bottom:
            faces.append(cls.grid([-hx, -hy, -hz], [x, 0, 0], [0, 0, z], 1, 1))  # -Y
        return cls.merge(faces)

    def add_box(self, name, size, material):
        return self.add_mesh(name, [self.box(size) + (material,)])

    def add_node(self, name, mesh=None, translation=None, rotation=None, scale=None, camera=None,
                 light=None, children=None, parent=None):
        node = {"name": name}
        if translation is not None:
            translation = [c * self.scale for c in translation]
        for key, value in (("mesh", mesh), ("camera", camera), ("translation", translation),
                           ("rotation", rotation), ("scale", scale), ("children", children)):
            if value is not None:
                node[key] = list(value) if isinstance(value, (list, tuple)) else value
        if light is not None:
            node["extensions"] = {"KHR_lights_punctual": {"light": light}}
        self.nodes.append(node)
        index = len(self.nodes) - 1
        if parent is None:
            self.root_nodes.append(index)
        else:
            self.nodes[parent].setdefault("children", []).append(index)
        return index

    def _add_light(self, light, light_range):
        if light["type"] != "directional":
            # Candela over a scaled distance: I·s² keeps the irradiance I/d² of every surface.
            light["intensity"] *= self.scale * self.scale
            if light_range is not None:
                light["range"] = light_range * self.scale
        self.lights.append(light)
        self.extensions_used.add("KHR_lights_punctual")
        return len(self.lights) - 1

    def add_point_light(self, name, position, intensity, color=(1.0, 1.0, 1.0), light_range=None, parent=None):
        light = self._add_light({"name": name, "type": "point", "color": list(color), "intensity": intensity},
                                light_range)
        return self.add_node(name, translation=position, light=light, parent=parent)

    def add_spot_light(self, name, position, target, intensity, inner_cone_angle, outer_cone_angle,
                       color=(1.0, 1.0, 1.0), light_range=None):
        """A spot light at `position` aimed at `target`; cone angles in radians from its axis."""
        light = self._add_light({"name": name, "type": "spot", "color": list(color), "intensity": intensity,
                                 "spot": {"innerConeAngle": inner_cone_angle, "outerConeAngle": outer_cone_angle}},
                                light_range)
        return self.add_node(name, translation=position, rotation=quaternion_looking(sub(target, position)),
                             light=light)

    def add_directional_light(self, name, direction, intensity, color=(1.0, 1.0, 1.0)):
        """A light at infinite distance whose rays travel along `direction`; lux."""
        light = self._add_light({"name": name, "type": "directional", "color": list(color), "intensity": intensity},
                                None)
        return self.add_node(name, rotation=quaternion_looking(direction), light=light)

    def add_camera(self, name, position, target, up=(0.0, 1.0, 0.0), yfov=0.69, znear=0.01, zfar=100.0):
        """A perspective camera node; glTF cameras look down their local -Z (§3.10.1)."""
        back = normalize(sub(position, target))
        right = normalize(cross(up, back))
        true_up = cross(back, right)
        self.cameras.append({"name": name, "type": "perspective",
                             "perspective": {"yfov": yfov, "znear": znear * self.scale, "zfar": zfar * self.scale}})
        return self.add_node(name, camera=len(self.cameras) - 1, translation=position,
                             rotation=quaternion_from_axes(right, true_up, back))

    def add_animation(self, name, channels):
        """One glTF animation (§3.11). channels: list of (node, path, times, values,
        interpolation) with path "translation" or "rotation" ([x, y, z, w] unit quaternions),
        interpolation "LINEAR" or "STEP"; times in seconds, strictly increasing. glTF has no
        loop flag: a looping animation repeats its first key at its end so that a player
        that wraps time (t mod duration) sees no jump."""
        samplers, gltf_channels = [], []
        for node, path, times, values, interpolation in channels:
            if path == "translation":
                values = [[c * self.scale for c in v] for v in values]
            accessor_type = {"translation": "VEC3", "rotation": "VEC4"}[path]
            samplers.append({"input": self._add_float_accessor(times, "SCALAR"),
                             "output": self._add_float_accessor(values, accessor_type),
                             "interpolation": interpolation})
            gltf_channels.append({"sampler": len(samplers) - 1, "target": {"node": node, "path": path}})
        self.animations.append({"name": name, "samplers": samplers, "channels": gltf_channels})
        return len(self.animations) - 1

    def triangle_count(self):
        return sum(self.accessors[p["indices"]]["count"] // 3 for m in self.meshes for p in m["primitives"])

    def write(self, directory=SCENE_DIR):
        """Writes <name>.gltf (and <name>.bin for a large buffer) into `directory`; returns the
        paths written."""
        os.makedirs(directory, exist_ok=True)
        gltf_path = os.path.join(directory, self.name + ".gltf")
        bin_path = os.path.join(directory, self.name + ".bin")
        if len(self.data) <= self.EMBED_LIMIT_BYTES:
            uri = "data:application/octet-stream;base64," + base64.b64encode(bytes(self.data)).decode()
            if os.path.exists(bin_path):  # left over from a larger version of the scene
                os.remove(bin_path)
            written = [gltf_path]
        else:
            uri = self.name + ".bin"
            with open(bin_path, "wb") as file:
                file.write(bytes(self.data))
            written = [gltf_path, bin_path]
        # Accessor bounds stay exact (they must equal the stored float32 values); every other
        # number is tidied.
        gltf = tidy({
            "asset": {"version": "2.0", "generator": "VisCache Scenes/generate_scenes.py"},
            "scene": 0,
            "scenes": [{"name": self.name, "nodes": self.root_nodes}],
            "nodes": self.nodes,
            "meshes": self.meshes,
            "materials": self.materials,
        })
        gltf["accessors"] = self.accessors
        gltf["bufferViews"] = self.buffer_views
        gltf["buffers"] = [{"byteLength": len(self.data), "uri": uri}]
        if self.animations:
            gltf["animations"] = self.animations
        if self.textures:
            gltf["images"] = self.images
            gltf["samplers"] = self.samplers
            gltf["textures"] = self.textures
        if self.cameras:
            gltf["cameras"] = tidy(self.cameras)
        if self.lights:
            gltf["extensions"] = {"KHR_lights_punctual": {"lights": tidy(self.lights)}}
        if self.extensions_used:
            gltf["extensionsUsed"] = sorted(self.extensions_used)
        with open(gltf_path, "w") as file:
            json.dump(gltf, file, indent=1)
            file.write("\n")
        return written


def add_cornell_room(builder, closed=False):
    """The room: x in [-1, 1], y in [0, 2], z in [-1, 1], open toward +Z where the camera is
    unless `closed`. One mesh, three primitives (white floor/ceiling/back(/front), red left
    wall, green right wall)."""
    white = builder.add_material("White", base_color=(0.73, 0.73, 0.73), roughness=0.9)
    red = builder.add_material("Red", base_color=(0.63, 0.065, 0.05), roughness=0.9)
    green = builder.add_material("Green", base_color=(0.14, 0.45, 0.091), roughness=0.9)
    quad = GltfBuilder.quad
    white_parts = [
        quad([-1, 0, 1], [2, 0, 0], [0, 0, -2]),   # floor, facing +Y
        quad([-1, 2, -1], [2, 0, 0], [0, 0, 2]),   # ceiling, facing -Y
        quad([-1, 0, -1], [2, 0, 0], [0, 2, 0]),   # back wall, facing +Z
    ]
    if closed:
        white_parts.append(quad([1, 0, 1], [-2, 0, 0], [0, 2, 0]))  # front wall, facing -Z
    white_walls = GltfBuilder.merge(white_parts)
    red_wall = quad([-1, 0, 1], [0, 0, -2], [0, 2, 0])    # x = -1, facing +X
    green_wall = quad([1, 0, -1], [0, 0, 2], [0, 2, 0])   # x = +1, facing -X
    room = builder.add_mesh("Room", [white_walls + (white,), red_wall + (red,), green_wall + (green,)])
    builder.add_node("Room", mesh=room)
    return white


def add_cornell_blocks(builder, material):
    """One unit block instanced twice: the same mesh under two node transforms (T·R·S)."""
    block = builder.add_box("Block", (1.0, 1.0, 1.0), material)
    builder.add_node("TallBlock", mesh=block, translation=(-0.35, 0.6, -0.3),
                     rotation=quaternion_about_y(0.3), scale=(0.6, 1.2, 0.6))
    builder.add_node("ShortBlock", mesh=block, translation=(0.35, 0.3, 0.3),
                     rotation=quaternion_about_y(-0.3), scale=(0.6, 0.6, 0.6))


def cornell_box(scale=1.0):
    """CornellBox: the default scene. Two blocks cast contact shadows and penumbrae from four
    point lights and one small emissive ceiling quad; everything is in view."""
    builder = GltfBuilder("CornellBox", scale)
    white = add_cornell_room(builder)
    add_cornell_blocks(builder, white)

    # An emissive quad just below the ceiling, facing down.
    emitter = builder.add_material("CeilingLight", base_color=(0.0, 0.0, 0.0), roughness=1.0,
                                   emissive=(1.0, 0.85, 0.7), emissive_strength=6.0)
    ceiling_light = builder.add_quad("CeilingLight", [-0.25, 1.995, -0.2], [0.5, 0, 0], [0, 0, 0.4], emitter)
    builder.add_node("CeilingLight", mesh=ceiling_light)

    # Four point lights near the ceiling corners. About 2 cd each gives white walls a
    # radiance near 0.5 (E ≈ Σ I·cosθ/d², L = ρE/π) when intensities are read as radiant
    # intensity, which keeps exposure 0 well inside the tone mapper's range.
    for i, (x, z) in enumerate(((-0.55, -0.55), (0.55, -0.55), (-0.55, 0.55), (0.55, 0.55))):
        builder.add_point_light("PointLight%d" % i, (x, 1.8, z), intensity=2.0, color=(1.0, 0.95, 0.9))

    builder.add_camera("Camera", position=(0.0, 1.0, 3.9), target=(0.0, 1.0, 0.0), yfov=0.69,
                       znear=0.01, zfar=100.0)
    return builder


def cornell_lights(scale=1.0):
    """CornellLights: many lights. A closed room (the camera is inside) lit only by an 8 × 8
    grid of small emissive ceiling tiles, one quad mesh instanced 64 times: 128 emissive
    triangles whose overlapping penumbrae a visibility cache must tell apart."""
    builder = GltfBuilder("CornellLights", scale)
    white = add_cornell_room(builder, closed=True)
    add_cornell_blocks(builder, white)

    emitter = builder.add_material("CeilingTile", base_color=(0.0, 0.0, 0.0), roughness=1.0,
                                   emissive=(1.0, 0.85, 0.7), emissive_strength=5.0)
    tile = builder.add_quad("CeilingTile", [-0.04, 0.0, -0.04], [0.08, 0, 0], [0, 0, 0.08], emitter)  # faces -Y
    for row in range(8):
        for column in range(8):
            builder.add_node("CeilingTile%d_%d" % (row, column), mesh=tile,
                             translation=(-0.7 + 0.2 * column, 1.995, -0.7 + 0.2 * row))

    # Inside the closed box, near the front wall, wide enough to see floor, blocks and ceiling.
    builder.add_camera("Camera", position=(0.0, 1.0, 0.97), target=(0.0, 0.9, -1.0), yfov=1.25,
                       znear=0.01, zfar=10.0)
    return builder


def pillars(scale=1.0, lights=None):
    """Pillars: many shadow boundaries. 8 × 8 square pillars on a ground plane among 256 point
    lights and 64 small downward emissive quads at mixed heights (some above the pillar tops,
    some at knee height): every shading point sees a different subset of lights.

    lights: a variant with about this many lights in all (a third of them emissive triangles,
    as in the committed scene), intensities scaled so the total power stays that of the
    committed scene; None writes the committed scene."""
    point_count, lamp_count, power_scale = 256, 64, 1.0
    if lights is not None:
        lamp_count = max(1, round(lights / 6))  # two emissive triangles per quad
        point_count = max(1, lights - 2 * lamp_count)
        power_scale = 384.0 / (point_count + 2 * lamp_count)
    builder = GltfBuilder("Pillars", scale)
    rng = random.Random(8)
    ground_material = builder.add_material("Ground", base_color=(0.6, 0.6, 0.58), roughness=0.8)
    pillar_material = builder.add_material("Pillar", base_color=(0.7, 0.68, 0.64), roughness=0.6)
    ground = builder.add_quad("Ground", [-12, 0, 12], [24, 0, 0], [0, 0, -24], ground_material)
    builder.add_node("Ground", mesh=ground)

    spacing, half_width, height = 2.0, 0.2, 3.0
    centres = [(-7.0 + spacing * i, -7.0 + spacing * j) for j in range(8) for i in range(8)]
    pillar_parts = [transform_part(GltfBuilder.box((2 * half_width, height, 2 * half_width), bottom=False),
                                   translation=(x, 0.5 * height, z)) for x, z in centres]
    builder.add_node("Pillars", mesh=builder.add_mesh("Pillars", [GltfBuilder.merge(pillar_parts) + (pillar_material,)]))

    def free_position(low, high):
        """A point over the pillar field that is not inside (or on) a pillar."""
        while True:
            x, z = -8.0 + 16.0 * rng.random(), -8.0 + 16.0 * rng.random()
            y = low + (high - low) * rng.random()
            if y > height or all(max(abs(x - cx), abs(z - cz)) > half_width + 0.05 for cx, cz in centres):
                return x, y, z

    for i in range(point_count):
        x, y, z = free_position(0.2, 4.0)
        warmth = rng.random()
        builder.add_point_light("Light%03d" % i, (x, y, z), intensity=0.08 * power_scale,
                                color=(1.0, 0.75 + 0.25 * warmth, 0.55 + 0.45 * warmth))

    emitter = builder.add_material("Lamp", base_color=(0.0, 0.0, 0.0), roughness=1.0,
                                   emissive=(0.8, 0.9, 1.0), emissive_strength=20.0 * power_scale)
    lamp_parts = []
    for i in range(lamp_count):
        x, y, z = free_position(0.5, 3.6)
        lamp_parts.append(GltfBuilder.quad([x - 0.05, y, z - 0.05], [0.1, 0, 0], [0, 0, 0.1]))  # faces -Y
    builder.add_node("Lamps", mesh=builder.add_mesh("Lamps", [GltfBuilder.merge(lamp_parts) + (emitter,)]))

    builder.add_camera("Camera", position=(0.0, 8.0, 14.0), target=(0.0, 0.8, 0.0), yfov=0.8,
                       znear=0.05, zfar=100.0)
    return builder


def blinds(scale=1.0):
    """Blinds: thin geometry, high-frequency visibility. A closed room whose only opening is a
    window covered by 40 slats 2 mm thick, tilted 35°, with 16 mm gaps; a bright emissive
    panel and a point light outside shine through the gaps and stripe the floor and walls."""
    builder = GltfBuilder("Blinds", scale)
    wall = builder.add_material("Wall", base_color=(0.75, 0.74, 0.7), roughness=0.9)
    floor_material = builder.add_material("Floor", base_color=(0.55, 0.45, 0.35), roughness=0.7)
    slat_material = builder.add_material("Slat", base_color=(0.85, 0.85, 0.85), metallic=0.0, roughness=0.4)
    quad = GltfBuilder.quad

    # Room x in [-2, 2], y in [0, 2.6], z in [-2, 2]; the window is in the +X wall,
    # y in [0.8, 2.0], z in [-0.8, 0.8]. Walls face inward.
    window_bottom, window_top, window_half = 0.8, 2.0, 0.8
    walls = GltfBuilder.merge([
        quad([-2, 2.6, -2], [4, 0, 0], [0, 0, 4]),            # ceiling, facing -Y
        quad([-2, 0, -2], [4, 0, 0], [0, 2.6, 0]),            # -Z wall, facing +Z
        quad([2, 0, 2], [-4, 0, 0], [0, 2.6, 0]),             # +Z wall, facing -Z
        quad([-2, 0, 2], [0, 0, -4], [0, 2.6, 0]),            # -X wall, facing +X
        # +X wall around the window opening, facing -X
        quad([2, 0, -2], [0, 0, 4], [0, window_bottom, 0]),
        quad([2, window_top, -2], [0, 0, 4], [0, 2.6 - window_top, 0]),
        quad([2, window_bottom, -2], [0, 0, 2 - window_half], [0, window_top - window_bottom, 0]),
        quad([2, window_bottom, window_half], [0, 0, 2 - window_half], [0, window_top - window_bottom, 0]),
    ])
    floor = quad([-2, 0, 2], [4, 0, 0], [0, 0, -4])
    builder.add_node("Room", mesh=builder.add_mesh("Room", [walls + (wall,), floor + (floor_material,)]))

    table = builder.add_box("Table", (0.8, 0.7, 0.8), wall)
    builder.add_node("Table", mesh=table, translation=(0.2, 0.35, 0.6), rotation=quaternion_about_y(0.4))

    slat_count, slat_depth, slat_thickness = 40, 0.025, 0.002
    pitch = (window_top - window_bottom) / slat_count
    slat = builder.add_box("Slat", (slat_depth, slat_thickness, 2 * window_half), slat_material)
    for i in range(slat_count):
        builder.add_node("Slat%02d" % i, mesh=slat, translation=(1.97, window_bottom + (i + 0.5) * pitch, 0.0),
                         rotation=quaternion_about_z(math.radians(35.0)))

    sky = builder.add_material("Sky", base_color=(0.0, 0.0, 0.0), roughness=1.0,
                               emissive=(0.75, 0.85, 1.0), emissive_strength=6.0)
    panel = builder.add_quad("SkyPanel", [3.2, 1.2, -1.5], [0, 0, 3.0], [0, 2.4, 0], sky)  # faces -X
    builder.add_node("SkyPanel", mesh=panel)
    builder.add_point_light("Sun", (4.5, 3.6, 0.6), intensity=12.0, color=(1.0, 0.93, 0.8))

    builder.add_camera("Camera", position=(-1.8, 1.5, 1.7), target=(1.2, 0.6, -0.5), yfov=1.1,
                       znear=0.01, zfar=20.0)
    return builder


def chunks_below_index_limit(parts):
    """Consecutive (positions, normals, indices) parts merged into groups of fewer than 65535
    vertices, so every group can use 16-bit indices (§3.7.2.1)."""
    groups, vertices = [], 0
    for part in parts:
        if not groups or vertices + len(part[0]) > MAX_UNSIGNED_SHORT_VERTICES:
            groups.append([])
            vertices = 0
        groups[-1].append(part)
        vertices += len(part[0])
    return [GltfBuilder.merge(group) for group in groups]


def lit_windows(rng, centre, size, cells, floor_height, lit_fraction):
    """Window quads a little in front of a building's four side facades, one per lit cell
    (floor × bay) with probability `lit_fraction`, each facing out of its facade."""
    cx, cz = centre
    width, depth = size
    bays_x, floors, bays_z = cells
    out = 0.05  # in front of the facade: coplanar emitters would fight it for every hit
    windows = []
    for floor in range(floors):
        y = floor * floor_height + 0.3 * floor_height
        up = [0.0, 0.45 * floor_height, 0.0]
        for a in range(bays_x):
            cell = width / bays_x
            x0, x1 = cx - 0.5 * width + (a + 0.25) * cell, cx + 0.5 * width - (a + 0.25) * cell
            if rng.random() < lit_fraction:  # +Z facade
                windows.append(GltfBuilder.quad([x0, y, cz + 0.5 * depth + out], [0.5 * cell, 0, 0], up))
            if rng.random() < lit_fraction:  # -Z facade
                windows.append(GltfBuilder.quad([x1, y, cz - 0.5 * depth - out], [-0.5 * cell, 0, 0], up))
        for b in range(bays_z):
            cell = depth / bays_z
            z0, z1 = cz - 0.5 * depth + (b + 0.25) * cell, cz + 0.5 * depth - (b + 0.25) * cell
            if rng.random() < lit_fraction:  # +X facade
                windows.append(GltfBuilder.quad([cx + 0.5 * width + out, y, z1], [0, 0, -0.5 * cell], up))
            if rng.random() < lit_fraction:  # -X facade
                windows.append(GltfBuilder.quad([cx - 0.5 * width - out, y, z0], [0, 0, 0.5 * cell], up))
    return windows


def city(scale=1.0, detail=1.0, night=False):
    """City: scale. A 10 × 10 grid of city blocks, four buildings each, with facades divided
    into floors and bays (110k triangles in a few primitives, so large BLASes) and 1,724
    emissive street-lamp quads (3,448 emissive triangles) along both sides of every street.

    detail: a variant whose facades have about detail × as many cells per side (so about
    detail² × the triangles) with the same buildings, lamps and camera; 1 writes the committed
    scene.

    night: NightCity, the same streets at night seen from the pavement: a quarter of all
    windows lit (about 17k emissive quads in front of the facades), so almost every light is
    hidden from almost every point by the buildings between."""
    builder = GltfBuilder("NightCity" if night else "City", scale)
    rng = random.Random(1000)
    window_rng = random.Random(1001)  # its own sequence: the buildings stay those of City
    windows = []
    facade_materials = [builder.add_material("Facade%d" % i, base_color=color, roughness=0.8)
                        for i, color in enumerate(((0.62, 0.6, 0.56), (0.5, 0.52, 0.56), (0.66, 0.55, 0.45),
                                                   (0.42, 0.42, 0.42)))]
    asphalt = builder.add_material("Asphalt", base_color=(0.25, 0.25, 0.26), roughness=0.9)

    blocks, block_size, street = 10, 40.0, 12.0
    pitch = block_size + street
    extent = blocks * pitch + street  # streets on all sides
    origin = -0.5 * extent
    ground = builder.add_quad("Ground", [origin, 0, -origin], [extent, 0, 0], [0, 0, -extent], asphalt)
    builder.add_node("Ground", mesh=ground)

    # Buildings: 2 × 2 lots per block, taller toward the centre (a downtown). Facades own
    # their vertices (flat normals, computed by the loader) and share them between floors
    # and bays. Primitives are filled up to the 16-bit index limit, one list per material.
    floor_height, bay_width = 3.5, 3.0
    primitives = [[] for _ in facade_materials]
    for bi in range(blocks):
        for bj in range(blocks):
            for li in range(2):
                for lj in range(2):
                    lot_x = origin + street + bi * pitch + li * 0.5 * block_size
                    lot_z = origin + street + bj * pitch + lj * 0.5 * block_size
                    width = 10.0 + 7.0 * rng.random()
                    depth = 10.0 + 7.0 * rng.random()
                    centre_distance = math.hypot(lot_x + 0.25 * block_size, lot_z + 0.25 * block_size) / (0.5 * extent)
                    tallness = max(0.0, 1.0 - centre_distance)
                    height = 7.0 + (10.0 + 60.0 * tallness * tallness) * (0.5 + rng.random())
                    floors = max(2, round(height / floor_height))
                    cells = (max(2, round(width / bay_width)), floors, max(2, round(depth / bay_width)))
                    if detail != 1.0:
                        # Only the tessellation changes: building sizes (whole floors) stay.
                        cells = tuple(max(1, round(c * detail)) for c in cells)
                    centre = (lot_x + 0.25 * block_size, lot_z + 0.25 * block_size)
                    part = GltfBuilder.box((width, floors * floor_height, depth), cells, bottom=False)
                    part = transform_part(part, translation=(centre[0], 0.5 * floors * floor_height, centre[1]))
                    m = min(int(rng.random() * len(facade_materials)), len(facade_materials) - 1)
                    primitives[m].append(part)
                    if night:
                        windows += lit_windows(window_rng, centre, (width, depth), cells, floor_height, 0.25)
    buildings = []
    for m, parts in enumerate(primitives):
        for positions, _, indices in chunks_below_index_limit(parts):
            buildings.append((positions, None, indices, facade_materials[m]))
    builder.add_node("Buildings", mesh=builder.add_mesh("Buildings", buildings))
    if night:
        window_material = builder.add_material("LitWindow", base_color=(0.0, 0.0, 0.0), roughness=1.0,
                                               emissive=(1.0, 0.78, 0.5), emissive_strength=4.0)
        builder.add_node("LitWindows", mesh=builder.add_mesh(
            "LitWindows", [chunk + (window_material,) for chunk in chunks_below_index_limit(windows)]))

    # Street lamps: a downward 0.6 m square 6 m up, every 13 m along both sides of every street,
    # bright enough (E ≈ 150 · 0.36 m² / 36 m² ≈ 1.5 below a lamp) to expose at exposure 0.
    lamp = builder.add_material("StreetLamp", base_color=(0.0, 0.0, 0.0), roughness=1.0,
                                emissive=(1.0, 0.75, 0.45), emissive_strength=150.0)
    lamp_parts = []
    spacing = 13.0
    along_count = int((extent - 4.0) // spacing)
    placed = []
    for s in range(blocks + 1):
        street_centre = origin + 0.5 * street + s * pitch
        for side in (-1.0, 1.0):
            offset = street_centre + side * (0.5 * street - 1.0)
            for k in range(along_count):
                a = origin + 2.0 + (k + 0.5) * (extent - 4.0) / along_count
                for x, z in ((offset, a), (a, offset)):  # streets along z, then along x
                    # At a crossing two rows may meet: overlapping coplanar emitters would
                    # flicker in primary visibility and shadow each other, so keep the first.
                    if any(abs(x - px) < 1.0 and abs(z - pz) < 1.0 for px, pz in placed if abs(x - px) < 1.0):
                        continue
                    placed.append((x, z))
                    lamp_parts.append(GltfBuilder.quad([x - 0.3, 6.0, z - 0.3], [0.6, 0, 0], [0, 0, 0.6]))
    builder.add_node("StreetLamps", mesh=builder.add_mesh("StreetLamps", [GltfBuilder.merge(lamp_parts) + (lamp,)]))

    if night:
        # On the pavement of the street along x = 0, looking down it past the downtown towers.
        builder.add_camera("Camera", position=(4.0, 1.7, 150.0), target=(-2.0, 14.0, 40.0), yfov=1.0,
                           znear=0.1, zfar=2000.0)
    else:
        builder.add_camera("Camera", position=(40.0, 70.0, 260.0), target=(0.0, 0.0, 60.0), yfov=0.9,
                           znear=0.5, zfar=2000.0)
    return builder


def orbit(scale=1.0):
    """Orbit: staleness. A plate circles (LINEAR rotation keys of its pivot, 4 s per turn)
    between a ring of point lights and the ground, a block jumps between four spots (STEP
    translation keys, once a second) and the camera travels around the scene (LINEAR
    translation and rotation keys, 8 s per turn): cached visibility goes stale every frame.
    Every animation ends on its first key, so it loops seamlessly."""
    builder = GltfBuilder("Orbit", scale)
    ground_material = builder.add_material("Ground", base_color=(0.65, 0.65, 0.65), roughness=0.8)
    plate_material = builder.add_material("Plate", base_color=(0.3, 0.35, 0.6), roughness=0.5)
    block_material = builder.add_material("Block", base_color=(0.7, 0.3, 0.2), roughness=0.6)
    ground = builder.add_quad("Ground", [-8, 0, 8], [16, 0, 0], [0, 0, -16], ground_material)
    builder.add_node("Ground", mesh=ground)
    post = builder.add_box("Post", (0.3, 1.6, 0.3), ground_material)
    for i, (x, z) in enumerate(((-2.5, -2.5), (2.5, 2.5))):
        builder.add_node("Post%d" % i, mesh=post, translation=(x, 0.8, z))

    for i in range(12):
        angle = 2.0 * math.pi * i / 12
        builder.add_point_light("RingLight%02d" % i, (2.5 * math.cos(angle), 3.2, 2.5 * math.sin(angle)),
                                intensity=1.2, color=(1.0, 0.95, 0.85))

    pivot = builder.add_node("PlatePivot", translation=(0.0, 1.6, 0.0))
    plate = builder.add_box("Plate", (1.4, 0.08, 1.0), plate_material)
    builder.add_node("Plate", mesh=plate, translation=(2.5, 0.0, 0.0), parent=pivot)
    turn_times = [float(k) for k in range(5)]
    # Quarter turns: LINEAR rotation keys are slerped along the shorter arc (§3.11), so keys
    # must be less than half a turn apart.
    turn_values = [quaternion_about_y(0.5 * math.pi * k) for k in range(5)]

    block = builder.add_box("Hopper", (0.6, 0.6, 0.6), block_material)
    hopper = builder.add_node("Hopper", mesh=block, translation=(1.2, 0.3, 0.0))
    hop_times = [0.0, 1.0, 2.0, 3.0, 4.0]
    hop_values = [(1.2, 0.3, 0.0), (0.0, 0.3, 1.2), (-1.2, 0.3, 0.0), (0.0, 0.3, -1.2), (1.2, 0.3, 0.0)]

    camera = builder.add_camera("Camera", position=(0.0, 5.0, 9.0), target=(0.0, 0.8, 0.0), yfov=0.8,
                                znear=0.05, zfar=100.0)
    camera_times, camera_positions, camera_rotations = [], [], []
    previous = None
    for k in range(17):
        angle = 2.0 * math.pi * k / 16
        position = (9.0 * math.sin(angle), 5.0 + 0.8 * math.sin(2.0 * angle), 9.0 * math.cos(angle))
        rotation = quaternion_looking(sub((0.0, 0.8, 0.0), position))
        if previous is not None and sum(a * b for a, b in zip(rotation, previous)) < 0.0:
            rotation = [-c for c in rotation]  # same rotation, the hemisphere nearer the last key
        camera_times.append(0.5 * k)
        camera_positions.append(position)
        camera_rotations.append(rotation)
        previous = rotation

    builder.add_animation("PlateOrbit", [(pivot, "rotation", turn_times, turn_values, "LINEAR")])
    builder.add_animation("HopperJumps", [(hopper, "translation", hop_times, hop_values, "STEP")])
    builder.add_animation("CameraFlight", [(camera, "translation", camera_times, camera_positions, "LINEAR"),
                                           (camera, "rotation", camera_times, camera_rotations, "LINEAR")])
    return builder


def sun(scale=1.0):
    """Sun: infinite distance. One directional light (a sun low in the sky: long shadows whose
    rays never end at the light) and one spot light over a yard of 240 randomly sized, turned
    boxes; the spot's cone edge crosses the clutter."""
    builder = GltfBuilder("Sun", scale)
    rng = random.Random(240)
    ground_material = builder.add_material("Ground", base_color=(0.55, 0.5, 0.42), roughness=0.9)
    clutter_materials = [builder.add_material("Clutter%d" % i, base_color=color, roughness=0.3 + 0.2 * i)
                         for i, color in enumerate(((0.7, 0.7, 0.7), (0.6, 0.3, 0.2), (0.25, 0.4, 0.6)))]
    ground = builder.add_quad("Ground", [-15, 0, 15], [30, 0, 0], [0, 0, -30], ground_material)
    builder.add_node("Ground", mesh=ground)

    parts = [[] for _ in clutter_materials]
    for i in range(240):
        size = (0.2 + 1.2 * rng.random(), 0.2 + 1.5 * rng.random() ** 2, 0.2 + 1.2 * rng.random())
        x, z = -9.0 + 18.0 * rng.random(), -9.0 + 18.0 * rng.random()
        yaw = math.pi * rng.random()
        m = min(int(rng.random() * len(clutter_materials)), len(clutter_materials) - 1)
        parts[m].append(transform_part(GltfBuilder.box(size, bottom=False), translation=(x, 0.5 * size[1], z), yaw=yaw))
    clutter = builder.add_mesh("Clutter", [GltfBuilder.merge(p) + (clutter_materials[m],) for m, p in enumerate(parts)])
    builder.add_node("Clutter", mesh=clutter)

    # From the camera's left: the long shadows run across the view, not away from it.
    builder.add_directional_light("Sun", direction=(0.7, -0.45, -0.55), intensity=2.2, color=(1.0, 0.92, 0.8))
    builder.add_spot_light("Spot", position=(2.0, 6.0, 1.0), target=(2.5, 0.0, 1.5), intensity=40.0,
                           inner_cone_angle=0.3, outer_cone_angle=0.45, color=(0.8, 0.9, 1.0))

    builder.add_camera("Camera", position=(13.0, 8.0, 13.0), target=(0.0, 0.0, 0.0), yfov=0.8,
                       znear=0.05, zfar=200.0)
    return builder


def random_frame(rng):
    """A uniformly random unit normal n with two unit tangents t, b (n, t, b right-handed)."""
    z = 2.0 * rng.random() - 1.0
    phi = 2.0 * math.pi * rng.random()
    n = [math.sqrt(1.0 - z * z) * math.cos(phi), math.sqrt(1.0 - z * z) * math.sin(phi), z]
    t = normalize(cross(n, [0.0, 1.0, 0.0] if abs(n[1]) < 0.9 else [1.0, 0.0, 0.0]))
    return n, t, cross(n, t)


def add_walled_ground(builder, half, wall_height, ground_material, wall_material):
    """A 2·half square ground with a wall round it wall_height high: a ray that leaves the wood
    low ends on the wall, not in the sky."""
    builder.add_node("Ground", mesh=builder.add_quad("Ground", [-half, 0, half], [2 * half, 0, 0], [0, 0, -2 * half],
                                                        ground_material))
    h = 0.5 * wall_height
    wall_parts = [transform_part(GltfBuilder.box((2 * half + 1.0, wall_height, 1.0), bottom=False), translation=t, yaw=y)
                  for t, y in (((0.0, h, half), 0.0), ((0.0, h, -half), 0.0),
                               ((half, h, 0.0), 0.5 * math.pi), ((-half, h, 0.0), 0.5 * math.pi))]
    builder.add_node("Wall", mesh=builder.add_mesh("Wall", [GltfBuilder.merge(wall_parts) + (wall_material,)]))


def add_forest_lamps(builder, rng, half, count, point_lights, heights, intensity):
    """`count` small lamps at random places under the crowns, at heights[0] + heights[1]·u: the
    first `point_lights` point lights, the rest emissive lanterns (0.12 m boxes)."""
    lantern = builder.add_material("Lantern", base_color=(0.0, 0.0, 0.0), roughness=1.0,
                                   emissive=(1.0, 0.7, 0.4), emissive_strength=60.0)
    lantern_mesh = builder.add_box("Lantern", (0.12, 0.12, 0.12), lantern)
    for k in range(count):
        x, z = (2.0 * rng.random() - 1.0) * (half - 2.0), (2.0 * rng.random() - 1.0) * (half - 2.0)
        y = heights[0] + heights[1] * rng.random()
        if k < point_lights:
            builder.add_point_light("Lamp%02d" % k, (x, y, z), intensity=intensity, color=(1.0, 0.8, 0.55))
        else:
            builder.add_node("Lantern%02d" % k, mesh=lantern_mesh, translation=(x, y, z))


def leaf_shapes(rng, count=1024):
    """`count` leaf shapes (an equilateral triangle 5-9 cm across about its centre, randomly
    turned), 9 floats each, reused by every leaf: generating a million leaves one frame at a
    time would take minutes in Python."""
    shapes = []
    for _ in range(count):
        _, t, b = random_frame(rng)
        theta = 2.0 * math.pi * rng.random()
        radius = 0.025 + 0.02 * rng.random()
        shapes.append([radius * (math.cos(theta + k * 2.0 * math.pi / 3) * t[i] +
                                 math.sin(theta + k * 2.0 * math.pi / 3) * b[i]) for k in range(3) for i in range(3)])
    return shapes


def add_crown(rng, leaves, shapes, centre, radii, count):
    """Appends `count` leaves (9 floats each) to the array('f') `leaves`, uniformly in the
    ellipsoid of horizontal radius radii[0] and vertical radius radii[1] about `centre`, each a
    random one of `shapes` (a power-of-two count)."""
    x, cy, z = centre
    rx, ry = radii
    mask = len(shapes) - 1
    placed = 0
    while placed < count:
        u, v, w = 2.0 * rng.random() - 1.0, 2.0 * rng.random() - 1.0, 2.0 * rng.random() - 1.0
        if u * u + v * v + w * w > 1.0:
            continue
        px, py, pz = x + rx * u, cy + ry * v, z + rx * w
        shape = shapes[int(len(shapes) * rng.random()) & mask]
        leaves.extend((px + shape[0], py + shape[1], pz + shape[2], px + shape[3], py + shape[4],
                       pz + shape[5], px + shape[6], py + shape[7], pz + shape[8]))
        placed += 1


def canopy(scale=1.0):
    """Canopy: a million high-frequency occluders. 144 trees whose crowns hold 1,000,080 leaf
    triangles (5-8 cm across, randomly turned: one 32-bit-indexed primitive, so one large
    BLAS) over a walled forest floor. A low sun shines through the leaves in small flecks and
    64 small lamps (48 point lights, 16 emissive lanterns) stand among the trunks; the camera
    stands inside, and every pixel sees geometry (no open sky)."""
    builder = GltfBuilder("Canopy", scale)
    rng = random.Random(4000)
    ground_material = builder.add_material("ForestFloor", base_color=(0.32, 0.27, 0.2), roughness=0.95)
    bark = builder.add_material("Bark", base_color=(0.35, 0.26, 0.18), roughness=0.9)
    leaf = builder.add_material("Leaf", base_color=(0.2, 0.42, 0.12), roughness=0.6)
    stone = builder.add_material("Wall", base_color=(0.5, 0.5, 0.48), roughness=0.85)
    half = 24.0
    add_walled_ground(builder, half, 8.0, ground_material, stone)  # up into the crowns

    trees, spacing = 12, 3.6
    leaves_per_tree = -(-1_000_000 // (trees * trees))
    shapes = leaf_shapes(rng)
    leaves = array.array("f")
    trunk_parts = []
    for i in range(trees):
        for j in range(trees):
            x = -0.5 * (trees - 1) * spacing + i * spacing + 0.8 * (2.0 * rng.random() - 1.0)
            z = -0.5 * (trees - 1) * spacing + j * spacing + 0.8 * (2.0 * rng.random() - 1.0)
            top = 5.0 + 1.5 * rng.random()
            trunk_parts.append(transform_part(GltfBuilder.box((0.3, top, 0.3), bottom=False),
                                              translation=(x, 0.5 * top, z), yaw=math.pi * rng.random()))
            rx, ry = 2.6 + 0.6 * rng.random(), 1.6 + 0.5 * rng.random()
            add_crown(rng, leaves, shapes, (x, top + 0.6 * ry, z), (rx, ry), leaves_per_tree)
    leaf_count = len(leaves) // 9
    builder.add_node("Trunks", mesh=builder.add_mesh("Trunks", [GltfBuilder.merge(trunk_parts) + (bark,)]))
    # Leaves own their vertices and carry no NORMAL (the loader computes flat normals).
    builder.add_node("Leaves", mesh=builder.add_mesh("Leaves", [(leaves, None, range(3 * leaf_count), leaf)]))

    builder.add_directional_light("Sun", direction=(0.35, -0.8, -0.45), intensity=3.0, color=(1.0, 0.93, 0.8))
    add_forest_lamps(builder, rng, half, 64, 48, (0.6, 2.0), 2.5)

    builder.add_camera("Camera", position=(-16.0, 2.2, 14.0), target=(-6.0, 0.0, 4.0), yfov=0.9,
                       znear=0.05, zfar=200.0)
    return builder


LEAF_TEXELS = 64


def leaf_card_texture(rng):
    """The leaf cards' texture, LEAF_TEXELS² RGBA: five pointed-oval leaves on a stem, alpha 255
    inside them and 0 between (about 40 % of the card is leaf), green varied per leaf."""
    n = LEAF_TEXELS
    leaves = []
    for k in range(5):
        angle = -0.9 + 0.45 * k + 0.1 * (2.0 * rng.random() - 1.0)
        length, width = 0.36 + 0.06 * rng.random(), 0.11 + 0.03 * rng.random()
        base = (0.5, 0.95 - 0.12 * k)
        leaves.append((base, angle, length, width, (40 + int(50 * rng.random()), 100 + int(70 * rng.random()),
                                                    25 + int(30 * rng.random()))))
    rows = []
    for y in range(n):
        row = bytearray()
        for x in range(n):
            u, v = (x + 0.5) / n, (y + 0.5) / n
            texel = (0, 0, 0, 0)
            if abs(u - 0.5) < 0.02 and v > 0.35:  # the stem
                texel = (70, 60, 30, 255)
            for (bu, bv), angle, length, width, colour in leaves:
                du, dv = u - bu, v - bv
                along = du * math.sin(angle) - dv * math.cos(angle)
                across = du * math.cos(angle) + dv * math.sin(angle)
                t = along / length
                if 0.0 < t < 1.0 and abs(across) < width * math.sin(math.pi * t) ** 0.8:
                    texel = colour + (255,)
            row += bytes(texel)
        rows.append(row)
    return png_bytes(n, n, rows)


def foliage(scale=1.0):
    """Foliage: alpha-tested leaf cards, the shadow rays real scenes spend most on. 96 trees
    whose crowns hold 36,864 cards (0.5 m quads, randomly turned) with one leaf texture, alpha
    MASK at 0.5: a ray that meets a card's bounds must test its texel to know whether it is
    blocked. A low sun makes leaf-shaped flecks on the ground, and 24 lamps (16 point lights, 8
    emissive lanterns) stand under the crowns. The camera stands inside the wood."""
    builder = GltfBuilder("Foliage", scale)
    rng = random.Random(5000)
    ground_material = builder.add_material("ForestFloor", base_color=(0.34, 0.29, 0.21), roughness=0.95)
    bark = builder.add_material("Bark", base_color=(0.35, 0.26, 0.18), roughness=0.9)
    stone = builder.add_material("Wall", base_color=(0.5, 0.5, 0.48), roughness=0.85)
    # Nearest filtering within a level, trilinear between: a mask keeps crisp edges up close.
    texture = builder.add_texture("LeafCard", leaf_card_texture(rng),
                                  {"magFilter": 9728, "minFilter": 9986, "wrapS": 33071, "wrapT": 33071})
    leaf = builder.add_masked_material("Leaf", texture)
    half = 16.0
    add_walled_ground(builder, half, 7.0, ground_material, stone)

    cards_per_tree, trees = 384, (12, 8)
    positions, texcoords, indices = array.array("f"), array.array("f"), []
    trunk_parts = []
    for i in range(trees[0]):
        for j in range(trees[1]):
            x = -0.5 * (trees[0] - 1) * 2.5 + i * 2.5 + 0.6 * (2.0 * rng.random() - 1.0)
            z = -0.5 * (trees[1] - 1) * 3.5 + j * 3.5 + 0.6 * (2.0 * rng.random() - 1.0)
            top = 3.5 + 1.0 * rng.random()
            trunk_parts.append(transform_part(GltfBuilder.box((0.2, top, 0.2), bottom=False),
                                              translation=(x, 0.5 * top, z), yaw=math.pi * rng.random()))
            rx, ry = 1.5 + 0.4 * rng.random(), 1.1 + 0.3 * rng.random()
            placed = 0
            while placed < cards_per_tree:
                a, b, c = 2.0 * rng.random() - 1.0, 2.0 * rng.random() - 1.0, 2.0 * rng.random() - 1.0
                if a * a + b * b + c * c > 1.0:
                    continue
                centre = (x + rx * a, top + 0.5 * ry + ry * b, z + rx * c)
                # A card 0.5 m square in a random plane (uniform normal), turned about it.
                _, t, bt = random_frame(rng)
                theta = 2.0 * math.pi * rng.random()
                eu = [0.25 * (math.cos(theta) * t[k] + math.sin(theta) * bt[k]) for k in range(3)]
                ev = [0.25 * (-math.sin(theta) * t[k] + math.cos(theta) * bt[k]) for k in range(3)]
                first = len(positions) // 3
                for su, sv, u, v in ((-1, -1, 0, 1), (1, -1, 1, 1), (1, 1, 1, 0), (-1, 1, 0, 0)):
                    positions.extend(centre[k] + su * eu[k] + sv * ev[k] for k in range(3))
                    texcoords.extend((u, v))
                indices += [first, first + 1, first + 2, first, first + 2, first + 3]
                placed += 1
    builder.add_node("Trunks", mesh=builder.add_mesh("Trunks", [GltfBuilder.merge(trunk_parts) + (bark,)]))
    # Cards own their vertices and carry no NORMAL (the loader computes flat normals).
    builder.add_node("LeafCards", mesh=builder.add_mesh("LeafCards", [(positions, None, indices, leaf, texcoords)]))

    builder.add_directional_light("Sun", direction=(0.3, -0.75, -0.55), intensity=3.0, color=(1.0, 0.93, 0.8))
    add_forest_lamps(builder, rng, half, 24, 16, (0.5, 1.5), 4.0)

    builder.add_camera("Camera", position=(-15.2, 2.4, 14.6), target=(-4.0, 0.9, 4.0), yfov=0.9,
                       znear=0.05, zfar=100.0)
    return builder


def add_room(builder, name, extent, wall_material, floor_material, front=True):
    """A room x in [-hx, hx], y in [0, height], z in [-hz, hz] seen from inside: ceiling and
    walls in one primitive, the floor in another; without `front` the +Z wall is left out."""
    hx, height, hz = extent
    quad = GltfBuilder.quad
    walls = [quad([-hx, height, -hz], [2 * hx, 0, 0], [0, 0, 2 * hz]),   # ceiling, facing -Y
             quad([-hx, 0, -hz], [2 * hx, 0, 0], [0, height, 0])]        # back, facing +Z
    if front:
        walls.append(quad([hx, 0, hz], [-2 * hx, 0, 0], [0, height, 0]))  # front, facing -Z
    walls += [quad([-hx, 0, hz], [0, 0, -2 * hz], [0, height, 0]),        # left, facing +X
              quad([hx, 0, -hz], [0, 0, 2 * hz], [0, height, 0])]         # right, facing -X
    floor = quad([-hx, 0, hz], [2 * hx, 0, 0], [0, 0, -2 * hz])
    builder.add_node(name, mesh=builder.add_mesh(name, [GltfBuilder.merge(walls) + (wall_material,),
                                                        floor + (floor_material,)]))


def grille(bars, pitch, bar_width, bar_depth):
    """A square grille of crossed bars in the plane y = 0, centred on the origin: `bars` bars
    along x and as many along z, `pitch` apart."""
    span = bars * pitch
    parts = []
    for k in range(bars):
        offset = -0.5 * span + (k + 0.5) * pitch
        parts.append(transform_part(GltfBuilder.box((span, bar_depth, bar_width)), translation=(0.0, 0.0, offset)))
        parts.append(transform_part(GltfBuilder.box((bar_width, bar_depth, span)), translation=(offset, -bar_depth, 0.0)))
    return GltfBuilder.merge(parts)


def gratings(scale=1.0):
    """Gratings: area lights seen through fine gratings. A closed hall lit by nine ceiling
    tubes, each at the top of a 50 cm deep housing closed by a grille of crossed 4 mm bars at a
    24 mm pitch, and by four wall panels behind vertical louvres; benches cast contact shadows
    into the striped light. The grille hangs far enough below its tube that the bars' shadow of
    one point of the tube repeats every pitch × 3.5 m / 0.5 m ≈ 17 cm on the floor, a few
    pixels: whether a light sample is visible changes from pixel to pixel, so a sample reused
    from a neighbour is often hidden here."""
    builder = GltfBuilder("Gratings", scale)
    white = builder.add_material("Plaster", base_color=(0.7, 0.7, 0.68), roughness=0.9)
    floor_material = builder.add_material("Floor", base_color=(0.45, 0.42, 0.4), roughness=0.7)
    metal = builder.add_material("Grille", base_color=(0.25, 0.25, 0.27), metallic=0.0, roughness=0.5)
    wood = builder.add_material("Bench", base_color=(0.55, 0.38, 0.22), roughness=0.7)
    hx, height, hz = 5.0, 3.5, 5.0
    add_room(builder, "Hall", (hx, height, hz), white, floor_material)

    panel = builder.add_material("Panel", base_color=(0.0, 0.0, 0.0), roughness=1.0,
                                 emissive=(1.0, 0.96, 0.9), emissive_strength=8.0)
    # Each ceiling light is a 2 cm strip (a tube, as in a louvred troffer): narrow across, so the
    # bars along it cast stripes on the floor (penumbra 2 cm × 3 m / 0.5 m = 12 cm, under the
    # 17 cm period), while the bars across it blur into a partial shadow.
    tube = builder.add_material("Tube", base_color=(0.0, 0.0, 0.0), roughness=1.0,
                                emissive=(1.0, 0.96, 0.9), emissive_strength=400.0)
    ceiling_panel = builder.add_quad("CeilingPanel", [-0.45, 0.0, -0.01], [0.9, 0, 0], [0, 0, 0.02], tube)  # faces -Y
    # The housing: four 1 cm walls around the panel down to the grille, so every ray that leaves
    # the panel downwards meets the grille. The grille (56 bars, 1.34 m) is turned against the
    # housing by up to 0.4 rad and still covers its 1 m opening (cos 0.4 + sin 0.4 < 1.34).
    depth = 0.5
    walls = [transform_part(GltfBuilder.box((1.02, depth, 0.01)), translation=(0.0, -0.5 * depth, 0.505 * side))
             for side in (-1.0, 1.0)]
    walls += [transform_part(GltfBuilder.box((0.01, depth, 1.0)), translation=(0.505 * side, -0.5 * depth, 0.0))
              for side in (-1.0, 1.0)]
    housing = builder.add_mesh("Housing", [GltfBuilder.merge(walls) + (white,)])
    ceiling_grille = builder.add_mesh("CeilingGrille", [grille(56, 0.024, 0.004, 0.004) + (metal,)])
    for row in range(3):
        for column in range(3):
            x, z = -3.0 + 3.0 * column, -3.0 + 3.0 * row
            builder.add_node("CeilingPanel%d_%d" % (row, column), mesh=ceiling_panel, translation=(x, height - 0.01, z))
            builder.add_node("Housing%d_%d" % (row, column), mesh=housing, translation=(x, height - 0.01, z))
            builder.add_node("CeilingGrille%d_%d" % (row, column), mesh=ceiling_grille,
                             translation=(x, height - 0.01 - depth, z), rotation=quaternion_about_y(0.2 * (row - column)))

    # Wall panels behind vertical louvres (fins 3 mm thick, 30 mm deep, 20 mm apart, turned 30°).
    wall_panel = builder.add_quad("WallPanel", [0.0, 0.0, -0.6], [0, 1.0, 0], [0, 0, 1.2], panel)  # faces +X
    fins = [transform_part(GltfBuilder.box((0.03, 1.0, 0.003)), translation=(0.0, 0.5, -0.6 + 0.02 * (k + 0.5)),
                           yaw=math.radians(30.0)) for k in range(60)]
    louvre = builder.add_mesh("Louvre", [GltfBuilder.merge(fins) + (metal,)])
    for k, (z, side) in enumerate(((-2.5, -1.0), (2.5, -1.0), (-2.5, 1.0), (2.5, 1.0))):
        yaw = 0.0 if side < 0 else math.pi
        builder.add_node("WallPanel%d" % k, mesh=wall_panel, translation=(side * (hx - 0.01), 0.8, z),
                         rotation=quaternion_about_y(yaw))
        builder.add_node("Louvre%d" % k, mesh=louvre, translation=(side * (hx - 0.06), 0.8, z),
                         rotation=quaternion_about_y(yaw))

    bench = builder.add_box("Bench", (1.6, 0.45, 0.5), wood)
    for k, (x, z, yaw) in enumerate(((-2.0, 0.5, 0.3), (1.5, -1.5, -0.5), (2.0, 2.2, 1.2), (-1.0, -2.8, 0.0))):
        builder.add_node("Bench%d" % k, mesh=bench, translation=(x, 0.225, z), rotation=quaternion_about_y(yaw))

    builder.add_camera("Camera", position=(-4.2, 1.8, 4.2), target=(1.0, 1.0, -1.0), yfov=1.1,
                       znear=0.01, zfar=30.0)
    return builder


def fans(scale=1.0):
    """Fans: occluders that move. Four ceiling fans (five blades each, a quarter turn every
    half second, LINEAR rotation keys) turn between 16 point lights and four emissive panels
    above and the floor; a row of louvres before a lit wall opens and closes (LINEAR, 4 s)
    and a cart rolls across the room (LINEAR, 6 s). The camera stands still, so every change
    in the image is the occluders' motion. Every animation ends on its first key and loops."""
    builder = GltfBuilder("Fans", scale)
    floor_material = builder.add_material("Floor", base_color=(0.6, 0.58, 0.55), roughness=0.8)
    wall = builder.add_material("Wall", base_color=(0.7, 0.7, 0.7), roughness=0.9)
    blade_material = builder.add_material("Blade", base_color=(0.35, 0.3, 0.25), roughness=0.6)
    cart_material = builder.add_material("Cart", base_color=(0.6, 0.2, 0.15), roughness=0.5)
    hx, height, hz = 6.0, 4.0, 6.0
    add_room(builder, "Room", (hx, height, hz), wall, floor_material, front=False)

    panel = builder.add_material("Panel", base_color=(0.0, 0.0, 0.0), roughness=1.0,
                                 emissive=(1.0, 0.95, 0.85), emissive_strength=6.0)
    ceiling_panel = builder.add_quad("CeilingPanel", [-0.3, 0.0, -0.3], [0.6, 0, 0], [0, 0, 0.6], panel)  # faces -Y
    blade = transform_part(GltfBuilder.box((1.1, 0.02, 0.22)), translation=(0.65, 0.0, 0.0))
    blades = [transform_part(blade, yaw=2.0 * math.pi * k / 5) for k in range(5)] + [GltfBuilder.box((0.25, 0.15, 0.25))]
    fan_mesh = builder.add_mesh("Fan", [GltfBuilder.merge(blades) + (blade_material,)])
    spin_times = [0.5 * k for k in range(5)]
    spin_values = [quaternion_about_y(0.5 * math.pi * k) for k in range(5)]
    channels = []
    for k, (x, z) in enumerate(((-2.5, -2.5), (2.5, -2.5), (-2.5, 2.5), (2.5, 2.5))):
        fan = builder.add_node("Fan%d" % k, mesh=fan_mesh, translation=(x, 2.6, z))
        channels.append((fan, "rotation", spin_times, spin_values if k % 2 == 0 else spin_values[::-1], "LINEAR"))
        builder.add_node("CeilingPanel%d" % k, mesh=ceiling_panel, translation=(x, height - 0.01, z))
        for i in range(4):
            angle = 2.0 * math.pi * (i + 0.5) / 4
            builder.add_point_light("FanLight%d_%d" % (k, i), (x + 0.7 * math.cos(angle), 3.3, z + 0.7 * math.sin(angle)),
                                    intensity=0.8, color=(1.0, 0.9, 0.75))

    # The lit back wall: an emissive strip behind twelve louvres that open and close together.
    builder.add_node("WallStrip", mesh=builder.add_quad("WallStrip", [-4.0, 0.6, -hz + 0.01], [8.0, 0, 0],
                                                        [0, 1.6, 0], panel))
    louvre = builder.add_box("Louvre", (8.0, 0.01, 0.14), blade_material)
    times = [0.0, 2.0, 4.0]
    openings = [quaternion_about_x(math.radians(a)) for a in (10.0, 80.0, 10.0)]
    for k in range(12):
        slat = builder.add_node("Louvre%02d" % k, mesh=louvre, translation=(0.0, 0.67 + 0.13 * k, -hz + 0.2),
                                rotation=openings[0])
        channels.append((slat, "rotation", times, openings, "LINEAR"))
    cart = builder.add_node("Cart", mesh=builder.add_box("Cart", (1.0, 0.8, 0.6), cart_material),
                            translation=(-4.0, 0.4, 0.5))
    channels.append((cart, "translation", [0.0, 3.0, 6.0], [(-4.0, 0.4, 0.5), (4.0, 0.4, -0.5), (-4.0, 0.4, 0.5)],
                     "LINEAR"))
    builder.add_animation("Motion", channels)

    builder.add_camera("Camera", position=(0.0, 3.2, 5.8), target=(0.0, 0.6, -1.5), yfov=1.05,
                       znear=0.01, zfar=40.0)
    return builder


SCENES = {"CornellBox": cornell_box, "CornellLights": cornell_lights, "Pillars": pillars, "Blinds": blinds,
          "City": city, "Orbit": orbit, "Sun": sun}
# The hard scenes of the benchmark (scripts/bench/run.py --suite hard): too large to commit
# (Canopy's buffer is 48 MB), written on demand with --output-dir, never into this folder.
HARD_SCENES = {"Canopy": canopy, "NightCity": lambda scale=1.0: city(scale, night=True), "Gratings": gratings,
               "Fans": fans, "Foliage": foliage}


def main(arguments):
    parser = argparse.ArgumentParser(description="Writes the committed glTF scenes (or scaled copies).")
    parser.add_argument("scenes", nargs="*", metavar="SCENE", help="scenes to write (default: all): " + ", ".join(SCENES))
    parser.add_argument("--scale", type=float, default=1.0,
                        help="multiply every length by this factor (intensities by its square)")
    parser.add_argument("--output-dir", default=None,
                        help="where to write (default: this folder; required with --scale)")
    parser.add_argument("--pillars-lights", type=int, default=None, metavar="N",
                        help="Pillars variant with about N lights (same total power); needs --output-dir")
    parser.add_argument("--city-detail", type=float, default=1.0, metavar="D",
                        help="City variant with D x the facade cells per side (about D^2 x the triangles); "
                             "needs --output-dir")
    parser.add_argument("--hard", action="store_true",
                        help="write the benchmark's hard scenes (%s) instead of the committed ones; needs "
                             "--output-dir" % ", ".join(HARD_SCENES))
    args = parser.parse_args(arguments)
    known = {**SCENES, **HARD_SCENES}
    unknown = [name for name in args.scenes if name not in known]
    if unknown:
        parser.error("unknown scene '%s'; expected one of: %s" % (unknown[0], ", ".join(known)))
    hard = [name for name in args.scenes if name in HARD_SCENES] or (list(HARD_SCENES) if args.hard else [])
    if hard and args.output_dir is None:
        parser.error("%s is a hard scene, generated for the benchmark: it needs --output-dir (it is not committed)"
                     % hard[0])
    if not (args.scale > 0.0 and math.isfinite(args.scale)):
        parser.error("--scale %r: expected a finite factor > 0" % args.scale)
    if args.scale != 1.0 and args.output_dir is None:
        parser.error("--scale needs --output-dir: scaled copies are not written over the committed scenes")
    if args.pillars_lights is not None and not 3 <= args.pillars_lights <= 1 << 20:
        parser.error("--pillars-lights %d: expected a light count in 3..1048576" % args.pillars_lights)
    if not (math.isfinite(args.city_detail) and 0.01 <= args.city_detail <= 16.0):
        parser.error("--city-detail %r: expected a factor in 0.01..16" % args.city_detail)
    variant = args.pillars_lights is not None or args.city_detail != 1.0
    if variant and args.output_dir is None:
        parser.error("--pillars-lights/--city-detail need --output-dir: variants are not written over the committed scenes")
    variant_options = {"Pillars": {"lights": args.pillars_lights}, "City": {"detail": args.city_detail}}
    directory = args.output_dir or SCENE_DIR
    for name in args.scenes or (HARD_SCENES if args.hard else SCENES):
        builder = known[name](args.scale, **variant_options.get(name, {}))
        for path in builder.write(directory):
            print(path)


if __name__ == "__main__":
    main(sys.argv[1:])
