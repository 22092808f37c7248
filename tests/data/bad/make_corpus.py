#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Writes the static bad-input corpus of tests/cli/bad_corpus_test.cc (and the fuzz seeds).

Every calibration and scene file here is the tiny dataset of tests/core/test_dataset.h
(RingCameras(3, 32, 24), TinySceneYaml) with exactly one thing broken; the file name says what.
Run it again after changing that dataset: /usr/bin/python3 tests/data/bad/make_corpus.py
"""
import math
import os
import struct
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))


def ring_cameras(count=3, width=32, height=24):
    cams = []
    for i in range(count):
        a = 2 * math.pi * i / count
        c = [3 * math.cos(a), 3 * math.sin(a), 1.5]
        f = [0 - c[0], 0 - c[1], 0.5 - c[2]]
        n = math.sqrt(sum(x * x for x in f))
        f = [x / n for x in f]
        r = [f[1] * 1 - f[2] * 0, f[2] * 0 - f[0] * 1, f[0] * 0 - f[1] * 0]  # forward x (0, 0, 1)
        n = math.sqrt(sum(x * x for x in r))
        r = [x / n for x in r]
        d = [f[1] * r[2] - f[2] * r[1], f[2] * r[0] - f[0] * r[2], f[0] * r[1] - f[1] * r[0]]
        R = [r, d, f]
        t = [-sum(R[k][j] * c[j] for j in range(3)) for k in range(3)]
        K = [[width, 0, (width - 1) / 2], [0, width, (height - 1) / 2], [0, 0, 1]]
        cams.append({"name": "cam%d" % i, "w": width, "h": height, "K": K, "R": R, "t": t, "dist": [0] * 5})
    return cams


def num(x):
    if isinstance(x, str):
        return x
    if math.isnan(x):
        return ".Nan"
    if math.isinf(x):
        return "-.Inf" if x < 0 else ".Inf"
    return repr(float(x))


def matrix(name, rows, cols, values):
    return ("      %s: !!opencv-matrix\n         rows: %d\n         cols: %d\n         dt: d\n         data: [ %s ]\n"
            % (name, rows, cols, ", ".join(num(v) for v in values)))


def calib_yaml(cams, extra=None):
    out = "%YAML:1.0\n---\ncameras:\n"
    for c in cams:
        out += "   -\n      name: %s\n      image_width: %s\n      image_height: %s\n" % (c["name"], c["w"], c["h"])
        out += matrix("K", 3, 3, [v for row in c["K"] for v in row])
        out += matrix("dist", 1, 5, c["dist"])
        out += matrix("R", 3, 3, [v for row in c["R"] for v in row])
        out += matrix("t", 3, 1, c["t"])
    return out


def write(rel, text, mode="w"):
    path = os.path.join(HERE, rel)
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, mode) as f:
        f.write(text)


def calib_cases():
    cases = {}
    c = ring_cameras(); c[1]["R"][1][2] = float("nan"); cases["nan_rotation"] = c
    c = ring_cameras(); c[2]["t"][0] = float("-inf"); cases["inf_translation"] = c
    c = ring_cameras(); c[0]["R"] = [[1.01 * v for v in row] for row in c[0]["R"]]; cases["non_orthonormal_rotation"] = c
    c = ring_cameras(); c[2]["K"][1][1] = 0; cases["singular_k"] = c
    c = ring_cameras(); c[2]["name"] = "cam1"; cases["duplicate_camera_name"] = c
    # Turned 180 degrees about its own y axis around its centre: the volume is behind it.
    c = ring_cameras(); flip = [-1, 1, -1]
    c[1]["R"] = [[flip[k] * v for v in c[1]["R"][k]] for k in range(3)]
    c[1]["t"] = [flip[k] * c[1]["t"][k] for k in range(3)]
    cases["camera_facing_away"] = c
    # Principal point far outside the image: every voxel projects off the 32x24 image.
    c = ring_cameras(); c[1]["K"][0][2] = 5000.0; cases["camera_seeing_none"] = c
    c = ring_cameras(); c[0]["w"] = '"wide"'; cases["wrong_type_image_width"] = c
    for name, cams in cases.items():
        write("calib/%s.yaml" % name, calib_yaml(cams))
    write("calib/valid.yaml", calib_yaml(ring_cameras()))


SCENE = """name: tiny
calibration: calib/cameras.yaml
frames: "frames/{camera}/{frame:06d}.png"
background: "background/{camera}/{frame:06d}.png"
frame_range: [0, 2]
background_range: [0, 1]
fps: 25
ground_z: 0.0
volume:
  min: [-0.5, -0.5, 0.0]
  max: [0.5, 0.5, 1.0]
voxel_size: 0.1
"""


def scene_cases():
    cases = {
        "empty_volume": SCENE.replace("max: [0.5, 0.5, 1.0]", "max: [-0.5, 0.5, 1.0]"),
        "inverted_volume": SCENE.replace("min: [-0.5, -0.5, 0.0]", "min: [0.5, 0.5, 1.0]").replace(
            "max: [0.5, 0.5, 1.0]", "max: [-0.5, -0.5, 0.0]"),
        "terabyte_voxel_size": SCENE.replace("voxel_size: 0.1", "voxel_size: 0.0001"),
        "overflowing_voxel_size": SCENE.replace("voxel_size: 0.1", "voxel_size: 1.0e-12"),
        "nan_voxel_size": SCENE.replace("voxel_size: 0.1", "voxel_size: .nan"),
        "wrong_type_volume": SCENE.replace("volume:\n  min: [-0.5, -0.5, 0.0]\n  max: [0.5, 0.5, 1.0]\n",
                                           "volume: [0, 1]\n"),
        "wrong_type_cameras": SCENE + "cameras: cam0\n",
        "wrong_type_fps": SCENE.replace("fps: 25", "fps: fast"),
        "unknown_key": SCENE.replace("voxel_size: 0.1", "voxelsize: 0.1"),
        "duplicate_camera_in_scene": SCENE + "cameras: [cam0, cam0]\n",
        "duplicate_key": SCENE + "fps: 30\n",
        "frame_range_past_the_frames": SCENE.replace("frame_range: [0, 2]", "frame_range: [0, 5]"),
    }
    for name, text in cases.items():
        write("scene/%s.yaml" % name, text)
    write("scene/valid.yaml", SCENE)


def png(width, height, rgb_rows):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    raw = b"".join(b"\x00" + bytes(row) for row in rgb_rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)) +
            chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def image_cases():
    rows = [[(x * 7 + y * 13 + k * 50) % 256 for x in range(32) for k in range(3)] for y in range(24)]
    good = png(32, 24, rows)
    write("image/truncated.png", good[: len(good) // 2], "wb")
    broken = bytearray(good)
    idat = broken.find(b"IDAT")
    for i in range(idat + 8, idat + 40):
        broken[i] ^= 0x5A  # the CRC no longer matches: libpng rejects the chunk
    write("image/corrupt_crc.png", bytes(broken), "wb")
    write("image/not_an_image.jpg", "this is not a JPEG\n")
    write("image/empty.png", "")


def map_cases():
    header = "# Octomap OcTree file\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
    write("map/garbage_payload.ot", header + "id ObscuraOccluderOcTree\nsize 1\nres 0.04\ndata\n" + "\x07" * 64)
    write("map/wrong_tree_type.ot", header + "id OcTree\nsize 1\nres 0.04\ndata\n" + "\x00" * 16)
    write("map/not_an_octomap.ot", "hello, I am not a map\n")
    write("vdb/garbage.vdb", " BDV" + "\x00" * 4 + "\xff" * 120)
    write("vdb/text.vdb", "not a vdb file\n")


def checkpoint_cases():
    write("checkpoint/not_json.json", "{ last_frame: 3,\n")
    write("checkpoint/wrong_types.json",
          '{"version": 1, "last_frame": "three", "options_hash": 7, "parameters": {}, "occluder_map": "", '
          '"occluder_volume": []}\n')
    write("checkpoint/map_outside_the_folder.json",
          '{"version": 1, "last_frame": 1, "options_hash": "0", "parameters": {}, '
          '"occluder_map": "../../../etc/passwd", "occluder_volume": []}\n')
    write("checkpoint/future_version.json",
          '{"version": 99, "last_frame": 1, "options_hash": "0", "parameters": {}, "occluder_map": "", '
          '"occluder_volume": []}\n')


if __name__ == "__main__":
    calib_cases()
    scene_cases()
    image_cases()
    map_cases()
    checkpoint_cases()
