#!/usr/bin/env python3
"""Writes the glTF fuzz target's seeds (tests/fuzz/corpus/gltf; tests/fuzz/fuzz_gltf.cpp):
each file is a selector byte (0: .gltf, 1: .glb) and a small model made here, a box with
normals, texture coordinates, a 2 x 2 PNG texture, a node tree and each alpha mode."""
import base64, json, pathlib, struct, zlib

OUT = pathlib.Path(__file__).resolve().parent / "corpus" / "gltf"


def png(width, height, rgba):
    rows = b"".join(b"\0" + bytes(rgba[y * width * 4:(y + 1) * width * 4]) for y in range(height))
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 6, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b""))


def box(mode, texture):
    pos, nrm, uv, idx = [], [], [], []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            base = len(pos)
            for a, b in ((-1, -1), (1, -1), (1, 1), (-1, 1)):
                p = [0.0, 0.0, 0.0]
                p[axis] = sign * 0.5
                p[(axis + 1) % 3] = a * 0.5
                p[(axis + 2) % 3] = b * 0.5
                pos.append(p)
                n = [0.0, 0.0, 0.0]
                n[axis] = sign
                nrm.append(n)
                uv.append([(a + 1) / 2, (b + 1) / 2])
            idx += [base, base + 1, base + 2, base, base + 2, base + 3]
    binary = (b"".join(struct.pack("<3f", *p) for p in pos) + b"".join(struct.pack("<3f", *n) for n in nrm)
              + b"".join(struct.pack("<2f", *t) for t in uv) + b"".join(struct.pack("<H", i) for i in idx))
    n = len(pos)
    views = [(0, 12 * n), (12 * n, 12 * n), (24 * n, 8 * n), (32 * n, 2 * len(idx))]
    doc = {
        "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
        "nodes": [{"children": [1], "translation": [0, 1, 0]}, {"mesh": 0, "rotation": [0, 0.383, 0, 0.924]}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
                                    "indices": 3, "material": 0}]}],
        "materials": [{"alphaMode": mode, "alphaCutoff": 0.4,
                       "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.4, 0.1, 0.6]}}],
        "bufferViews": [{"buffer": 0, "byteOffset": o, "byteLength": l} for o, l in views],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3",
             "min": [-0.5] * 3, "max": [0.5] * 3},
            {"bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": n, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5123, "count": len(idx), "type": "SCALAR"}],
    }
    image = png(2, 2, [255, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 255, 255, 255, 255, 0])
    if texture:
        doc["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"] = {"index": 0}
        doc["textures"] = [{"source": 0}]
    return doc, binary, image


def gltf(mode, texture):
    doc, binary, image = box(mode, texture)
    doc["buffers"] = [{"byteLength": len(binary),
                       "uri": "data:application/octet-stream;base64," + base64.b64encode(binary).decode()}]
    if texture:
        doc["images"] = [{"uri": "data:image/png;base64," + base64.b64encode(image).decode()}]
    return b"\0" + json.dumps(doc).encode()


def glb(mode, texture):
    doc, binary, image = box(mode, texture)
    if texture:
        doc["bufferViews"].append({"buffer": 0, "byteOffset": len(binary), "byteLength": len(image)})
        doc["images"] = [{"bufferView": 4, "mimeType": "image/png"}]
        binary += image
    binary += b"\0" * (-len(binary) % 4)
    doc["buffers"] = [{"byteLength": len(binary)}]
    text = json.dumps(doc).encode()
    text += b" " * (-len(text) % 4)
    body = struct.pack("<I4s", len(text), b"JSON") + text + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return b"\1" + struct.pack("<4sII", b"glTF", 2, 12 + len(body)) + body


OUT.mkdir(parents=True, exist_ok=True)
(OUT / "box_opaque.gltf").write_bytes(gltf("OPAQUE", False))
(OUT / "box_mask_textured.gltf").write_bytes(gltf("MASK", True))
(OUT / "box_blend_textured.glb").write_bytes(glb("BLEND", True))
(OUT / "box_opaque.glb").write_bytes(glb("OPAQUE", False))
