#!/usr/bin/env python3
"""Writes the seed corpus of the libFuzzer targets (tests/fuzz/corpus/<target>/seed-*) from
valid examples: the sim board and URDF, a small PLY, the protocol's command lines, candump lines,
CANopen and F/T frames. Run from the repository root; the fuzzers add what they find beside."""
import os
import struct
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CORPUS = os.path.join(ROOT, "tests", "fuzz", "corpus")


def put(target, name, data):
    folder = os.path.join(CORPUS, target)
    os.makedirs(folder, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    with open(os.path.join(folder, "seed-" + name), "wb") as out:
        out.write(data)


def read(path):
    with open(os.path.join(ROOT, path), "rb") as f:
        return f.read()


# Commands: docs/command-protocol.md.
for i, line in enumerate([
        "hold", "gravity", "stop", "reset", "status",
        "move_joints 0 -0.785 0 -2.356 0 1.571 0.785 5",
        "move_joints 0 0 0 0.5 0 0 0 1", "move_joints 0 0 abc", "approach 0.01 -0.02 0.05",
        "contact -0.004", "contact -0.02", "raster -0.01 -0.01 0.02 0.02 0.002 0.01",
        "raster 0 0 0.02 0.02 0 0.01", "fly", "  contact\t0.001\r\n", "contact 1e308",
        "contact nan", "move_joints 0 -0.785 0 -2.356 0 1.571 0.785 0x10"]):
    put("command_parser", "%02d" % i, line)

# Board and URDF.
put("board_yaml", "sim", read("boards/sim/board.yaml"))
put("urdf_model", "panda", read("boards/sim/panda.urdf"))

# PLY: a unit square as two triangles, ASCII and binary little-endian, and a quad (fanned).
vertices = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0)]
faces = [(0, 1, 2), (0, 2, 3)]
header = "ply\nformat %s 1.0\nelement vertex 4\nproperty double x\nproperty double y\n" \
         "property double z\nelement face %d\nproperty list uchar int vertex_indices\nend_header\n"
ascii_ply = header % ("ascii", 2) + "".join("%g %g %g\n" % v for v in vertices) + \
    "".join("3 %d %d %d\n" % f for f in faces)
put("ply_reader", "square_ascii", ascii_ply)
binary = (header % ("binary_little_endian", 2)).encode()
binary += b"".join(struct.pack("<3d", *v) for v in vertices)
binary += b"".join(struct.pack("<B3i", 3, *f) for f in faces)
put("ply_reader", "square_binary", binary)
quad = ("ply\nformat ascii 1.0\ncomment a quad and an extra property\nelement vertex 4\n"
        "property float x\nproperty float y\nproperty float z\nproperty uchar red\n"
        "element face 1\nproperty list uchar uint vertex_indices\nend_header\n"
        "0 0 0 1\n1 0 0 2\n1 1 0 3\n0 1 0 4\n4 0 1 2 3\n")
put("ply_reader", "quad_ascii", quad)

# Candump lines: the formats of tests/can/candump_test.cpp.
candump = [
    "(1436509052.249713) can0 123#11223344", "(1436509052.250000) can0 12345678#DEAD",
    "(1436509052.251000) can0 7FF#R", "(1436509052.251500) can0 100#R8",
    "(1436509052.252000) can1 181##1A0A1A2A3A4A5A6A7A8A9AAAB",
    "(1436509052.252100) can0 0A0##0DEAD", "(1436509052.253000) can0 000#",
    "(1436509052.254000) can0 20000040#0000000000000000"]
put("candump_line", "log", "\n".join(candump) + "\n")
for i, line in enumerate(candump):
    put("candump_line", "%02d" % i, line)


def frame(can_id, payload, fd=False, extended=False):
    """fuzz::readFrame's encoding: flags, id u32, length, payload."""
    flags = (1 if fd else 0) | (2 if extended else 0) | (0x10 if fd else 0)
    return struct.pack("<BIB", flags, can_id, len(payload)) + bytes(payload)


# CANopen decoders: byte 0 selects the SDO transfer (bit 0 upload, node = 1 + (byte >> 1)).
node = 1
put("canopen_frames", "download_done", bytes([0]) + frame(0x580 + node, [0x60, 0x17, 0x10, 0, 0, 0, 0, 0]))
put("canopen_frames", "upload_done", bytes([1]) + frame(0x580 + node, [0x4B, 0x76, 0x60, 0, 0x66, 0x03, 0, 0]))
put("canopen_frames", "abort", bytes([1]) + frame(0x580 + node, [0x80, 0x76, 0x60, 0, 0x00, 0x00, 0x02, 0x06]))
put("canopen_frames", "segmented", bytes([1]) + frame(0x580 + node, [0x41, 0x76, 0x60, 0, 8, 0, 0, 0]))
tpdo1 = struct.pack("<HiH", 0x0637, 123456, 0xFFF0)
put("canopen_frames", "tpdo", bytes([0]) + frame(0x181, tpdo1) + frame(0x281, struct.pack("<i", -500)))
fd_tpdo1 = struct.pack("<Hiih", 0x0637, 123456, -500, -16)
put("canopen_frames", "tpdo_fd", bytes([0]) + frame(0x181, fd_tpdo1, fd=True))

# The master: run cycles (ops < 0x80), then foreign frames (op 0x80 + frame).
ops = bytes([15] * 12)  # 192 ms: the emulators boot and start-up completes
for name, extra in [
        ("startup", b""),
        ("emcy", bytes([0x80]) + frame(0x081, [0x10, 0x23, 0x01, 0, 0, 0, 0, 0]) + bytes([3])),
        ("heartbeat_preop", bytes([0x80]) + frame(0x701, [0x7F]) + bytes([3])),
        ("fault_statusword", bytes([0x80]) + frame(0x181, struct.pack("<HiH", 0x0008, 0, 0)) + bytes([3])),
        ("foreign", bytes([0x80]) + frame(0x123, [1, 2, 3]) + bytes([0x80]) + frame(0x12345, [], extended=True) + bytes([1]))]:
    put("canopen_master", name, bytes([0]) + ops + extra)
    put("canopen_master", name + "_fd", bytes([1]) + ops + extra.replace(bytes([0x80, 0x00]), bytes([0x80, 0x11])))

# F/T: base 0x020 (boards/sim), replies base+5 then base+6; a request echo and a foreign frame.
first = struct.pack("<4h", 200, 40, -100, -8)
ft = b""
for counter in range(4):
    ft += frame(0x025, first) + frame(0x026, struct.pack("<2hHH", 600, 12, 0, counter))
put("ft_frames", "samples", ft)
put("ft_frames", "saturated", frame(0x025, struct.pack("<4h", 32767, 0, 0, 0)) +
    frame(0x026, struct.pack("<2hHH", 0, 0, 0x0400, 1)))
put("ft_frames", "incomplete", frame(0x026, struct.pack("<2hHH", 0, 0, 0, 1)) + frame(0x020, [2]) +
    frame(0x025, first, fd=True) + frame(0x027, [1, 2]))

# Mesh channel (capacity 32 vertices / 48 triangles, see mesh_channel_fuzz.cpp): byte 0 is the
# mode (bit 0 overlay, bit 1 fix checksums); patches are (offset u16, length u8, bytes) over the
# image where slot 1 holds the published mesh.
SLOT_BYTES = (64 + 32 * 24 + 48 * 12 + 63) // 64 * 64
SLOT1 = 64 + SLOT_BYTES


def patch(offset, data):
    return struct.pack("<HB", offset, len(data)) + data


for name, mode, patches in [
        ("pristine", 0, b""),
        ("nan_vertex", 2, patch(SLOT1 + 64, struct.pack("<d", float("nan")))),
        ("far_vertex", 2, patch(SLOT1 + 64 + 16, struct.pack("<d", 1e9))),
        ("bad_index", 2, patch(SLOT1 + 64 + 32 * 24, struct.pack("<i", 100))),
        ("negative_index", 2, patch(SLOT1 + 64 + 32 * 24 + 4, struct.pack("<i", -1))),
        ("fewer_vertices", 2, patch(SLOT1 + 20, struct.pack("<I", 20))),
        ("too_many_vertices", 0, patch(SLOT1 + 20, struct.pack("<I", 33))),
        ("bad_checksum", 0, patch(SLOT1 + 36, struct.pack("<I", 1))),
        ("torn_slot", 0, patch(SLOT1, struct.pack("<Q", 3))),
        ("bad_slot_magic", 0, patch(SLOT1 + 8, struct.pack("<Q", 7))),
        ("published_slot_2", 0, patch(20, struct.pack("<I", 2))),
        ("slot_0", 0, patch(20, struct.pack("<I", 0))),
        ("nothing_published", 0, patch(24, struct.pack("<Q", 0))),
        ("huge_capacity", 0, patch(12, struct.pack("<II", 0xFFFFFFFF, 0xFFFFFFFF))),
        ("zero_capacity", 0, patch(12, struct.pack("<II", 0, 0))),
        ("slot_bytes", 0, patch(32, struct.pack("<Q", 64))),
        ("zero_nonce", 0, patch(40, struct.pack("<Q", 0))),
        ("bad_magic", 0, patch(0, b"IUSSMSH2")),
        ("overlay_header", 1, bytes(64))]:
    put("mesh_channel", name, bytes([mode]) + patches)

print("seeds written under", os.path.relpath(CORPUS, ROOT), file=sys.stderr)
