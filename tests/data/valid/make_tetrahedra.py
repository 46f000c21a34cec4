#!/usr/bin/env python3
"""Writes the unit tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1) of a z-up world, faces
outward, in every mesh format shaderlamps reads (glTF y up, as its specification has it),
with nothing but Python's standard library: an importer test (geometry/mesh_io_test.cc)
reads files written by a program other than ours, and scripts/fuzz starts its mesh target
from them. Run from this folder; the output is committed."""
import base64
import json
import struct
import zlib

POSITIONS = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TRIANGLES = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]  # counter-clockwise seen from outside
# glTF is y up: its files store a z-up (x, y, z) as (x, z, -y).
GLTF_POSITIONS = [(x, z, -y) for x, y, z in POSITIONS]
# Texture coordinates per vertex, v = 0 at the image's bottom (OBJ's and PLY's convention;
# glTF counts v from the top, so it stores 1 - v). STL and OFF have none.
UVS = [(0.125, 0.25), (0.875, 0.25), (0.125, 0.75), (0.5, 0.625)]


def face_normal(t):
    a, b, c = (POSITIONS[i] for i in t)
    u = [b[k] - a[k] for k in range(3)]
    v = [c[k] - a[k] for k in range(3)]
    n = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
    length = sum(x * x for x in n) ** 0.5
    return tuple(x / length for x in n)


def write_text(name, text):
    with open(name, "w", newline="\n") as f:
        f.write(text)


def write_bytes(name, data):
    with open(name, "wb") as f:
        f.write(data)


def ply_header(encoding):
    return ("ply\nformat %s 1.0\ncomment a unit tetrahedron\nelement vertex 4\n"
            "property float x\nproperty float y\nproperty float z\nproperty float s\n"
            "property float t\nelement face 4\nproperty list uchar int vertex_indices\n"
            "end_header\n" % encoding)


def gltf_document(buffer, uri):
    positions_size = 4 * 12
    buffer_entry = {"byteLength": len(buffer)}
    if uri is not None:
        buffer_entry["uri"] = uri
    return {
        "asset": {"version": "2.0", "generator": "tests/data/valid/make_tetrahedra.py"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "name": "tetrahedron"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "TEXCOORD_0": 2}, "indices": 1,
                                    "material": 0}]}],
        "materials": [{"name": "white", "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 1]}}],
        "buffers": [buffer_entry],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": positions_size, "target": 34962},
            {"buffer": 0, "byteOffset": positions_size, "byteLength": 24, "target": 34963},
            {"buffer": 0, "byteOffset": positions_size + 24, "byteLength": 4 * 8, "target": 34962},
        ],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
             "min": [min(p[k] for p in GLTF_POSITIONS) for k in range(3)],
             "max": [max(p[k] for p in GLTF_POSITIONS) for k in range(3)]},
            {"bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR"},
            {"bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2"},
        ],
    }


# FBX: the polygons' vertex indices with each polygon's last index i written as -(i + 1); the
# texture coordinates per polygon corner through an index (ByPolygonVertex, IndexToDirect), as
# Blender and Maya write them. The file's frame (GlobalSettings): Maya's and Blender's (x right,
# y up, +z to the front; centimetres, so the coordinates are glTF's times 100), or 3ds Max's
# (x right, z up, -y to the front; here in metres, UnitScaleFactor 100).
FBX_INDICES = [i if k < 2 else -i - 1 for t in TRIANGLES for k, i in enumerate(t)]
FBX_UV_INDICES = [i for t in TRIANGLES for i in t]
FBX_FRAMES = {
    "y_up_cm": {"positions": [100 * c for p in GLTF_POSITIONS for c in p], "UnitScaleFactor": 1.0,
                "axes": [("UpAxis", 1), ("UpAxisSign", 1), ("FrontAxis", 2), ("FrontAxisSign", 1),
                         ("CoordAxis", 0), ("CoordAxisSign", 1)]},
    "z_up_m": {"positions": [c for p in POSITIONS for c in p], "UnitScaleFactor": 100.0,
               "axes": [("UpAxis", 2), ("UpAxisSign", 1), ("FrontAxis", 1), ("FrontAxisSign", -1),
                        ("CoordAxis", 0), ("CoordAxisSign", 1)]},
}


def fbx_tree(frame):
    """The FBX 7.4 document as (name, properties, children) nodes; a property is
    ("I" | "L" | "D" | "S" | "d" | "i", value)."""
    settings = [("P", [("S", name.encode()), ("S", b"int"), ("S", b"Integer"), ("S", b""), ("I", value)], [])
                for name, value in FBX_FRAMES[frame]["axes"]]
    settings.append(("P", [("S", b"UnitScaleFactor"), ("S", b"double"), ("S", b"Number"), ("S", b""),
                           ("D", FBX_FRAMES[frame]["UnitScaleFactor"])], []))
    geometry = ("Geometry", [("L", 100), ("S", b"tetrahedron\0\x01Geometry"), ("S", b"Mesh")], [
        ("Vertices", [("d", FBX_FRAMES[frame]["positions"])], []),
        ("PolygonVertexIndex", [("i", FBX_INDICES)], []),
        ("LayerElementUV", [("I", 0)], [
            ("MappingInformationType", [("S", b"ByPolygonVertex")], []),
            ("ReferenceInformationType", [("S", b"IndexToDirect")], []),
            ("UV", [("d", [c for uv in UVS for c in uv])], []),
            ("UVIndex", [("i", FBX_UV_INDICES)], [])]),
        ("Layer", [("I", 0)], [
            ("LayerElement", [], [("Type", [("S", b"LayerElementUV")], []), ("TypedIndex", [("I", 0)], [])])])])
    model = ("Model", [("L", 200), ("S", b"tetrahedron\0\x01Model"), ("S", b"Mesh")], [("Version", [("I", 232)], [])])
    return [
        ("FBXHeaderExtension", [], [("FBXHeaderVersion", [("I", 1003)], []), ("FBXVersion", [("I", 7400)], [])]),
        ("GlobalSettings", [], [("Version", [("I", 1000)], []), ("Properties70", [], settings)]),
        ("Objects", [], [geometry, model]),
        ("Connections", [], [("C", [("S", b"OO"), ("L", 200), ("L", 0)], []),
                             ("C", [("S", b"OO"), ("L", 100), ("L", 200)], [])]),
    ]


def fbx_binary(nodes):
    """Binary FBX 7.4 (32-bit record words), arrays zlib-compressed as the FBX SDK writes them."""
    def property_bytes(kind, value):
        if kind == "S":
            return b"S" + struct.pack("<I", len(value)) + value
        if kind in "di":
            raw = struct.pack("<%d%s" % (len(value), kind), *value)
            packed = zlib.compress(raw)
            return kind.encode() + struct.pack("<III", len(value), 1, len(packed)) + packed
        return kind.encode() + struct.pack({"I": "<i", "L": "<q", "D": "<d"}[kind], value)

    def node_bytes(node, offset):
        name, properties, children = node
        listed = b"".join(property_bytes(*p) for p in properties)
        body = listed
        at = offset + 13 + len(name) + len(listed)
        for child in children:
            child_bytes = node_bytes(child, at)
            body += child_bytes
            at += len(child_bytes)
        if children:
            body += b"\0" * 13
            at += 13
        return struct.pack("<IIIB", at, len(properties), len(listed), len(name)) + name.encode() + body

    out = b"Kaydara FBX Binary  \0\x1a\0" + struct.pack("<I", 7400)
    for node in nodes:
        out += node_bytes(node, len(out))
    return out + b"\0" * 13


def fbx_ascii(nodes, depth=0):
    """ASCII FBX 7.4: arrays as '*N { a: ... }', strings in double quotes."""
    def value_text(kind, value):
        if kind == "S":  # a binary object name "name\0\x01Class" is "Class::name" in ASCII
            name, _, class_name = value.partition(b"\0\x01")
            return '"%s"' % ((class_name + b"::" + name) if class_name else name).decode()
        return "%r" % value if kind == "D" else str(value)

    text = ""
    for name, properties, children in nodes:
        tabs = "\t" * depth
        arrays = [p for p in properties if p[0] in "di"]
        if arrays:
            values = arrays[0][1]
            text += "%s%s: *%d {\n%s\ta: %s\n%s}\n" % (tabs, name, len(values), tabs,
                                                    ",".join("%g" % v for v in values), tabs)
            continue
        line = "%s%s: %s" % (tabs, name, ", ".join(value_text(*p) for p in properties))
        text += line.rstrip() + (" {\n%s%s}\n" % (fbx_ascii(children, depth + 1), tabs) if children else "\n")
    return text


def collada(positions, up_axis, metres_per_unit):
    """COLLADA 1.4.1: positions and texture coordinates per vertex, one <triangles>, in the frame
    its <asset> declares (SketchUp writes Z_UP in inches, Blender Z_UP in metres)."""
    def floats(values):
        return " ".join("%g" % v for v in values)
    corners = " ".join("%d %d" % (i, i) for t in TRIANGLES for i in t)
    return """<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset>
    <unit meter="%g"/>
    <up_axis>%s</up_axis>
  </asset>
  <library_geometries>
    <geometry id="tetrahedron">
      <mesh>
        <source id="positions">
          <float_array id="positions-array" count="12">%s</float_array>
          <technique_common>
            <accessor source="#positions-array" count="4" stride="3">
              <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <source id="uvs">
          <float_array id="uvs-array" count="8">%s</float_array>
          <technique_common>
            <accessor source="#uvs-array" count="4" stride="2">
              <param name="S" type="float"/><param name="T" type="float"/>
            </accessor>
          </technique_common>
        </source>
        <vertices id="vertices">
          <input semantic="POSITION" source="#positions"/>
        </vertices>
        <triangles count="4">
          <input semantic="VERTEX" source="#vertices" offset="0"/>
          <input semantic="TEXCOORD" source="#uvs" offset="1" set="0"/>
          <p>%s</p>
        </triangles>
      </mesh>
    </geometry>
  </library_geometries>
  <library_visual_scenes>
    <visual_scene id="scene">
      <node id="tetrahedron-node">
        <instance_geometry url="#tetrahedron"/>
      </node>
    </visual_scene>
  </library_visual_scenes>
  <scene>
    <instance_visual_scene url="#scene"/>
  </scene>
</COLLADA>
""" % (metres_per_unit, up_axis, floats(c for p in positions for c in p), floats(c for uv in UVS for c in uv),
       corners)


def three_ds():
    """3DS (3ds Max's old format, z up): the main chunk, the editor's mesh version and one object
    with its vertices, texture coordinates and faces (each chunk a 2-byte id and a 4-byte
    length with its 6-byte head)."""
    def chunk(chunk_id, payload):
        return struct.pack("<HI", chunk_id, 6 + len(payload)) + payload
    vertices = chunk(0x4110, struct.pack("<H", len(POSITIONS)) +
                     b"".join(struct.pack("<3f", *p) for p in POSITIONS))
    uvs = chunk(0x4140, struct.pack("<H", len(UVS)) + b"".join(struct.pack("<2f", *uv) for uv in UVS))
    faces = chunk(0x4120, struct.pack("<H", len(TRIANGLES)) +
                  b"".join(struct.pack("<4H", *t, 0) for t in TRIANGLES))
    mesh = chunk(0x4000, b"tetrahedron\0" + chunk(0x4100, vertices + uvs + faces))
    editor = chunk(0x3D3D, chunk(0x3D3E, struct.pack("<I", 3)) + mesh)
    return chunk(0x4D4D, chunk(0x0002, struct.pack("<I", 3)) + editor)


def main():
    write_text("tetrahedron.obj", "# a unit tetrahedron\n" +
               "".join("v %g %g %g\n" % p for p in POSITIONS) +
               "".join("vt %g %g\n" % uv for uv in UVS) +
               "".join("f %d/%d %d/%d %d/%d\n" % (a + 1, a + 1, b + 1, b + 1, c + 1, c + 1)
                       for a, b, c in TRIANGLES))
    write_text("tetrahedron.off", "OFF\n4 4 0\n" + "".join("%g %g %g\n" % p for p in POSITIONS) +
               "".join("3 %d %d %d\n" % t for t in TRIANGLES))
    write_text("tetrahedron_ascii.ply", ply_header("ascii") +
               "".join("%g %g %g %g %g\n" % (p + uv) for p, uv in zip(POSITIONS, UVS)) +
               "".join("3 %d %d %d\n" % t for t in TRIANGLES))
    write_bytes("tetrahedron_binary.ply", ply_header("binary_little_endian").encode() +
                b"".join(struct.pack("<5f", *(p + uv)) for p, uv in zip(POSITIONS, UVS)) +
                b"".join(struct.pack("<B3i", 3, *t) for t in TRIANGLES))

    stl = "solid tetrahedron\n"
    for t in TRIANGLES:
        stl += " facet normal %g %g %g\n  outer loop\n" % face_normal(t)
        stl += "".join("   vertex %g %g %g\n" % POSITIONS[i] for i in t)
        stl += "  endloop\n endfacet\n"
    write_text("tetrahedron_ascii.stl", stl + "endsolid tetrahedron\n")
    binary_stl = b"a unit tetrahedron".ljust(80, b" ") + struct.pack("<I", len(TRIANGLES))
    for t in TRIANGLES:
        binary_stl += struct.pack("<3f", *face_normal(t))
        binary_stl += b"".join(struct.pack("<3f", *POSITIONS[i]) for i in t) + b"\0\0"
    write_bytes("tetrahedron_binary.stl", binary_stl)

    buffer = (b"".join(struct.pack("<3f", *p) for p in GLTF_POSITIONS) +
              struct.pack("<12H", *[i for t in TRIANGLES for i in t]) +
              b"".join(struct.pack("<2f", u, 1 - v) for u, v in UVS))
    uri = "data:application/octet-stream;base64," + base64.b64encode(buffer).decode()
    write_text("tetrahedron.gltf", json.dumps(gltf_document(buffer, uri), indent=1) + "\n")
    # GLB: a 12-byte header, then a JSON chunk and a BIN chunk, each padded to 4 bytes.
    json_chunk = json.dumps(gltf_document(buffer, None)).encode()
    json_chunk += b" " * (-len(json_chunk) % 4)
    bin_chunk = buffer + b"\0" * (-len(buffer) % 4)
    body = (struct.pack("<II", len(json_chunk), 0x4E4F534A) + json_chunk +
            struct.pack("<II", len(bin_chunk), 0x004E4942) + bin_chunk)
    write_bytes("tetrahedron.glb", struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)

    write_text("tetrahedron_z_up.dae", collada(POSITIONS, "Z_UP", 1))
    write_text("tetrahedron_y_up_cm.dae", collada([tuple(100 * c for c in p) for p in GLTF_POSITIONS], "Y_UP", 0.01))
    write_bytes("tetrahedron.3ds", three_ds())
    write_bytes("tetrahedron_binary.fbx", fbx_binary(fbx_tree("y_up_cm")))
    write_text("tetrahedron_ascii.fbx", "; FBX 7.4.0 project file\n" + fbx_ascii(fbx_tree("z_up_m")))


if __name__ == "__main__":
    main()
