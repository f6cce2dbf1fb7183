#!/usr/bin/python3
"""Writes the small committed glTF 2.0 scenes of this folder, each a named hard case.

Standard library only. Every scene is self-contained: one .gltf whose single buffer is
embedded as a base64 data URI. Run from anywhere:

    /usr/bin/python3 Scenes/generate_scenes.py            # all scenes
    /usr/bin/python3 Scenes/generate_scenes.py CornellBox # only the named ones

Units are metres; point-light intensities are candela (KHR_lights_punctual).
"""
import base64
import json
import math
import os
import struct
import sys

SCENE_DIR = os.path.dirname(os.path.abspath(__file__))

# glTF 2.0 constants (§3.6.2.2 and §3.7.2.1 of the specification).
FLOAT = 5126
UNSIGNED_SHORT = 5123
UNSIGNED_INT = 5125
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


class GltfBuilder:
    """Accumulates meshes, materials, nodes, lights and a camera, then writes one .gltf."""

    def __init__(self, name):
        self.name = name
        self.data = bytearray()
        self.buffer_views = []
        self.accessors = []
        self.meshes = []
        self.materials = []
        self.nodes = []
        self.root_nodes = []
        self.lights = []
        self.cameras = []
        self.extensions_used = set()

    # ---- raw data ----------------------------------------------------------------------------

    def _add_buffer_view(self, payload, target, byte_stride=None):
        while len(self.data) % 4:  # §3.6.2.4: accessor data aligned to its component size
            self.data.append(0)
        view = {"buffer": 0, "byteOffset": len(self.data), "byteLength": len(payload), "target": target}
        if byte_stride:
            view["byteStride"] = byte_stride
        self.data += payload
        self.buffer_views.append(view)
        return len(self.buffer_views) - 1

    def _add_vec3_accessor(self, values):
        payload = b"".join(struct.pack("<3f", *v) for v in values)
        accessor = {"bufferView": self._add_buffer_view(payload, ARRAY_BUFFER), "componentType": FLOAT,
                    "count": len(values), "type": "VEC3"}
        # §3.7.2.1: POSITION accessors must carry min and max (harmless on NORMAL).
        accessor["min"] = [min(v[i] for v in values) for i in range(3)]
        accessor["max"] = [max(v[i] for v in values) for i in range(3)]
        self.accessors.append(accessor)
        return len(self.accessors) - 1

    def _add_index_accessor(self, indices):
        component = UNSIGNED_SHORT if max(indices) < 65536 else UNSIGNED_INT
        payload = struct.pack("<%d%s" % (len(indices), "H" if component == UNSIGNED_SHORT else "I"), *indices)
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

    def add_mesh(self, name, primitives):
        """primitives: list of (positions, normals, indices, material)."""
        gltf_primitives = []
        for positions, normals, indices, material in primitives:
            gltf_primitives.append({"attributes": {"POSITION": self._add_vec3_accessor(positions),
                                                   "NORMAL": self._add_vec3_accessor(normals)},
                                    "indices": self._add_index_accessor(indices),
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
    def box(cls, size):
        """Geometry of an axis-aligned box centred on the origin with outward faces."""
        hx, hy, hz = (0.5 * s for s in size)
        x, y, z = 2 * hx, 2 * hy, 2 * hz
        return cls.merge([
            cls.quad([-hx, -hy, hz], [x, 0, 0], [0, y, 0]),    # +Z
            cls.quad([hx, -hy, -hz], [-x, 0, 0], [0, y, 0]),   # -Z
            cls.quad([hx, -hy, hz], [0, 0, -z], [0, y, 0]),    # +X
            cls.quad([-hx, -hy, -hz], [0, 0, z], [0, y, 0]),   # -X
            cls.quad([-hx, hy, hz], [x, 0, 0], [0, 0, -z]),    # +Y
            cls.quad([-hx, -hy, -hz], [x, 0, 0], [0, 0, z]),   # -Y
        ])

    def add_box(self, name, size, material):
        return self.add_mesh(name, [self.box(size) + (material,)])

    def add_node(self, name, mesh=None, translation=None, rotation=None, scale=None, camera=None,
                 light=None, children=None, parent=None):
        node = {"name": name}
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

    def add_point_light(self, name, position, intensity, color=(1.0, 1.0, 1.0), light_range=None):
        light = {"name": name, "type": "point", "color": list(color), "intensity": intensity}
        if light_range is not None:
            light["range"] = light_range
        self.lights.append(light)
        self.extensions_used.add("KHR_lights_punctual")
        return self.add_node(name, translation=position, light=len(self.lights) - 1)

    def add_camera(self, name, position, target, up=(0.0, 1.0, 0.0), yfov=0.69, znear=0.01, zfar=100.0):
        """A perspective camera node; glTF cameras look down their local -Z (§3.10.1)."""
        back = normalize(sub(position, target))
        right = normalize(cross(up, back))
        true_up = cross(back, right)
        self.cameras.append({"name": name, "type": "perspective",
                             "perspective": {"yfov": yfov, "znear": znear, "zfar": zfar}})
        return self.add_node(name, camera=len(self.cameras) - 1, translation=position,
                             rotation=quaternion_from_axes(right, true_up, back))

    def write(self, directory=SCENE_DIR):
        gltf = {
            "asset": {"version": "2.0", "generator": "VisCache Scenes/generate_scenes.py"},
            "scene": 0,
            "scenes": [{"name": self.name, "nodes": self.root_nodes}],
            "nodes": self.nodes,
            "meshes": self.meshes,
            "materials": self.materials,
            "accessors": self.accessors,
            "bufferViews": self.buffer_views,
            "buffers": [{"byteLength": len(self.data),
                         "uri": "data:application/octet-stream;base64," + base64.b64encode(bytes(self.data)).decode()}],
        }
        if self.cameras:
            gltf["cameras"] = self.cameras
        if self.lights:
            gltf["extensions"] = {"KHR_lights_punctual": {"lights": self.lights}}
        if self.extensions_used:
            gltf["extensionsUsed"] = sorted(self.extensions_used)
        path = os.path.join(directory, self.name + ".gltf")
        with open(path, "w") as file:
            json.dump(gltf, file, indent=1)
            file.write("\n")
        return path


def add_cornell_room(builder):
    """The room: x in [-1, 1], y in [0, 2], z in [-1, 1], open toward +Z where the camera is.
    One mesh, three primitives (white floor/ceiling/back, red left wall, green right wall)."""
    white = builder.add_material("White", base_color=(0.73, 0.73, 0.73), roughness=0.9)
    red = builder.add_material("Red", base_color=(0.63, 0.065, 0.05), roughness=0.9)
    green = builder.add_material("Green", base_color=(0.14, 0.45, 0.091), roughness=0.9)
    quad = GltfBuilder.quad
    white_walls = GltfBuilder.merge([
        quad([-1, 0, 1], [2, 0, 0], [0, 0, -2]),   # floor, facing +Y
        quad([-1, 2, -1], [2, 0, 0], [0, 0, 2]),   # ceiling, facing -Y
        quad([-1, 0, -1], [2, 0, 0], [0, 2, 0]),   # back wall, facing +Z
    ])
    red_wall = quad([-1, 0, 1], [0, 0, -2], [0, 2, 0])    # x = -1, facing +X
    green_wall = quad([1, 0, -1], [0, 0, 2], [0, 2, 0])   # x = +1, facing -X
    room = builder.add_mesh("Room", [white_walls + (white,), red_wall + (red,), green_wall + (green,)])
    builder.add_node("Room", mesh=room)
    return white


def cornell_box():
    """CornellBox: the default scene. Two blocks cast contact shadows and penumbrae from four
    point lights and one small emissive ceiling quad; everything is in view."""
    builder = GltfBuilder("CornellBox")
    white = add_cornell_room(builder)

    # One unit block instanced twice: the same mesh under two node transforms (T·R·S).
    block = builder.add_box("Block", (1.0, 1.0, 1.0), white)
    builder.add_node("TallBlock", mesh=block, translation=(-0.35, 0.6, -0.3),
                     rotation=quaternion_about_y(0.3), scale=(0.6, 1.2, 0.6))
    builder.add_node("ShortBlock", mesh=block, translation=(0.35, 0.3, 0.3),
                     rotation=quaternion_about_y(-0.3), scale=(0.6, 0.6, 0.6))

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


SCENES = {"CornellBox": cornell_box}


def main(names):
    for name in names or SCENES:
        if name not in SCENES:
            sys.exit("unknown scene '%s'; expected one of: %s" % (name, ", ".join(SCENES)))
        print(SCENES[name]().write())


if __name__ == "__main__":
    main(sys.argv[1:])
