"""Tests of tools/python/tangent_send.py, the reference sender for the live ingest socket.

    /usr/bin/python3 -m unittest discover -s tests/python -v      (from the repository root)

Python 3.11 standard library + numpy (Debian's python3-numpy). The PNGs are built here with zlib
and a filter encoder of our own, independent of the decoder under test; the messages are read
back with struct, field by field, following live/README.md#the-ingest-message.
"""

from __future__ import annotations

import contextlib
import io
import os
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import zlib

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(ROOT, "tools", "python", "tangent_send.py")
MOVING_BOX = os.path.join(ROOT, "data", "scenes", "moving_box")
BIG_DEPTH = os.path.join(ROOT, "data", "scenes", "tabletop_3cam", "front_top", "depth", "000000.png")
sys.path.insert(0, os.path.dirname(TOOL))

import tangent_send as ts  # noqa: E402

PYTHON = sys.executable or "/usr/bin/python3"


# ------------------------------------------------------------------------------------------
# A PNG writer for the tests: explicit filter type per row, forward filters written out by hand.

def _chunk(ctype: bytes, body: bytes) -> bytes:
    return struct.pack(">I", len(body)) + ctype + body + struct.pack(">I", zlib.crc32(ctype + body))


def _filter_row(kind: int, row: bytes, prev: bytes, bpp: int) -> bytes:
    """Forward PNG filter of one scanline (predictions from the unfiltered bytes)."""
    out = bytearray(len(row))
    for i, x in enumerate(row):
        a = row[i - bpp] if i >= bpp else 0
        b = prev[i]
        c = prev[i - bpp] if i >= bpp else 0
        if kind == 0:
            p = 0
        elif kind == 1:
            p = a
        elif kind == 2:
            p = b
        elif kind == 3:
            p = (a + b) // 2
        elif kind == 4:
            est = a + b - c
            pa, pb, pc = abs(est - a), abs(est - b), abs(est - c)
            p = a if pa <= pb and pa <= pc else (b if pb <= pc else c)
        else:
            raise ValueError(kind)
        out[i] = (x - p) & 0xFF
    return bytes([kind]) + bytes(out)


def make_png(samples: np.ndarray, colour_type: int, bit_depth: int, filters, *, palette=None,
             interlace: int = 0, idat_parts: int = 1) -> bytes:
    """samples: (H, W) or (H, W, channels) of the stored values; filters: one type per row (cycled)."""
    h, w = samples.shape[:2]
    channels = 1 if samples.ndim == 2 else samples.shape[2]
    dtype = ">u2" if bit_depth == 16 else "u1"
    raw = samples.astype(dtype).reshape(h, -1).view(np.uint8).reshape(h, -1)
    bpp = max(1, channels * bit_depth // 8)
    filters = list(filters)
    lines, prev = [], bytes(raw.shape[1])
    for r in range(h):
        row = raw[r].tobytes()
        lines.append(_filter_row(filters[r % len(filters)], row, prev, bpp))
        prev = row
    data = zlib.compress(b"".join(lines), 6)
    out = b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, bit_depth, colour_type, 0, 0, interlace))
    if palette is not None:
        out += _chunk(b"PLTE", bytes(palette))
    step = max(1, -(-len(data) // idat_parts))
    for i in range(0, len(data), step):
        out += _chunk(b"IDAT", data[i:i + step])
    return out + _chunk(b"IEND", b"")


def reference_unfilter(png: bytes) -> bytes:
    """A plain per-byte reconstruction (the PNG spec, literally) to check the vectorised one."""
    header = ts.read_png_header(png)
    idat = b"".join(body for ctype, body in ts._chunks(png, "x") if ctype == b"IDAT")
    raw = zlib.decompress(idat)
    channels = {0: 1, 2: 3, 3: 1, 4: 2, 6: 4}[header.colour_type]
    bpp = channels * header.bit_depth // 8
    rb = header.width * bpp
    prev, out = bytearray(rb), bytearray()
    for r in range(header.height):
        kind = raw[r * (rb + 1)]
        x = bytearray(raw[r * (rb + 1) + 1:(r + 1) * (rb + 1)])
        for i in range(rb):
            a = x[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if kind == 1:
                x[i] = (x[i] + a) & 0xFF
            elif kind == 2:
                x[i] = (x[i] + b) & 0xFF
            elif kind == 3:
                x[i] = (x[i] + (a + b) // 2) & 0xFF
            elif kind == 4:
                est = a + b - c
                pa, pb, pc = abs(est - a), abs(est - b), abs(est - c)
                x[i] = (x[i] + (a if pa <= pb and pa <= pc else (b if pb <= pc else c))) & 0xFF
        out += x
        prev = x
    return bytes(out)


def _rng():
    return np.random.default_rng(20261221)


def _samples(shape, high, rng):
    """Rows of the full range and rows of tiny values 0..3, two of three (so there are neighbourhoods
    of tiny values only: Paeth ties of every kind, e.g. a = 3, b = 0, c = 2, and zero differences)."""
    full = rng.integers(0, high, size=shape)
    small = rng.integers(0, 4, size=shape)
    rows = np.arange(shape[0]) % 3 != 0
    full[rows] = small[rows]
    return full


# ------------------------------------------------------------------------------------------

class PngDecoding(unittest.TestCase):
    KINDS = {  # name: (colour type, bit depth, channels, max value + 1, expected dtype)
        "grey8": (0, 8, 1, 256, np.uint8),
        "grey16": (0, 16, 1, 65536, np.uint16),
        "palette8": (3, 8, 1, 256, np.uint8),
        "rgb8": (2, 8, 3, 256, np.uint8),
    }

    def _check(self, name, filters, h=7, w=9):
        colour, depth, channels, high, dtype = self.KINDS[name]
        shape = (h, w) if channels == 1 else (h, w, channels)
        expected = _samples(shape, high, _rng()).astype(dtype)
        palette = bytes(range(256)) * 3 if colour == 3 else None
        png = make_png(expected, colour, depth, filters, palette=palette)
        got = ts.decode_png(png)
        self.assertEqual(got.dtype, dtype)
        self.assertEqual(got.shape, expected.shape)
        np.testing.assert_array_equal(got, expected)

    def test_every_filter_type_every_kind(self):
        for name in self.KINDS:
            for kind in range(5):
                with self.subTest(kind=name, filter=kind):
                    self._check(name, [kind])

    def test_mixed_filters_per_row(self):
        # every transition between filter types, so Sub/Up/None rows sit between Average/Paeth rows
        order = [0, 1, 2, 3, 4, 4, 3, 2, 1, 0, 3, 0, 4, 1, 3, 2, 4, 0, 2, 3, 1, 4, 2]
        for name in self.KINDS:
            with self.subTest(kind=name):
                self._check(name, order, h=len(order), w=13)
            with self.subTest(kind=name, start="easy rows before and after"):
                self._check(name, [1, 2, 0, 4, 3, 2, 1], h=7, w=5)

    def test_one_pixel_wide_and_one_row_high(self):
        for name in self.KINDS:
            for filters in ([4], [3], [1, 2, 3, 4, 0]):
                with self.subTest(kind=name, filters=filters, size="1 wide"):
                    self._check(name, filters, h=6, w=1)
                with self.subTest(kind=name, filters=filters, size="1 high"):
                    self._check(name, filters, h=1, w=11)

    def test_palette_gives_indices_not_colours(self):
        ids = np.array([[0, 1, 2], [3, 2, 1]], np.uint8)
        palette = [0, 0, 0, 128, 0, 0, 0, 128, 0, 128, 128, 0]  # DAVIS-like colours
        got = ts.decode_png(make_png(ids, 3, 8, [4], palette=palette))
        self.assertEqual(got.ndim, 2)
        np.testing.assert_array_equal(got, ids)

    def test_rgba_drops_alpha_and_grey_alpha_keeps_grey(self):
        rgba = _samples((5, 6, 4), 256, _rng()).astype(np.uint8)
        got = ts.decode_png(make_png(rgba, 6, 8, [0, 1, 2, 3, 4]))
        self.assertEqual(got.shape, (5, 6, 3))
        np.testing.assert_array_equal(got, rgba[:, :, :3])
        ga = rgba[:, :, :2]
        got = ts.decode_png(make_png(ga, 4, 8, [4, 3]))
        np.testing.assert_array_equal(got, ga[:, :, 0])

    def test_several_idat_chunks(self):
        img = _samples((20, 17), 65536, _rng()).astype(np.uint16)
        np.testing.assert_array_equal(ts.decode_png(make_png(img, 0, 16, [4, 1, 3], idat_parts=5)), img)

    def test_16_bit_is_big_endian_in_the_file(self):
        img = np.array([[0x0102, 0xFF00, 1]], np.uint16)
        png = make_png(img, 0, 16, [0])
        got = ts.decode_png(png)
        self.assertEqual(got.tolist(), [[0x0102, 0xFF00, 1]])

    def test_refusals(self):
        img = np.zeros((4, 4), np.uint8)
        cases = {
            "interlaced": make_png(img, 0, 8, [0], interlace=1),
            "4-bit grey": b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", struct.pack(">IIBBBBB", 4, 4, 4, 0, 0, 0, 0))
            + _chunk(b"IDAT", zlib.compress(bytes(4 * 3))) + _chunk(b"IEND", b""),
            "16-bit RGB": make_png(np.zeros((2, 2, 3), np.uint16), 2, 16, [0]),
            "not a PNG": b"GIF89a" + bytes(40),
        }
        good = make_png(img, 0, 8, [0])
        cases["CRC"] = good[:-20] + bytes([good[-20] ^ 0xFF]) + good[-19:]
        cases["truncated"] = good[:len(good) // 2]
        bad_filter = zlib.compress(bytes([7]) + bytes(4) + bytes([0]) * 15)
        cases["filter type 7"] = (b"\x89PNG\r\n\x1a\n" + _chunk(b"IHDR", struct.pack(">IIBBBBB", 4, 4, 8, 0, 0, 0, 0))
                                  + _chunk(b"IDAT", bad_filter) + _chunk(b"IEND", b""))
        expected_words = {"interlaced": "interlaced", "4-bit grey": "4-bit grey", "16-bit RGB": "16-bit RGB",
                          "not a PNG": "not a PNG", "CRC": "CRC", "truncated": "truncated",
                          "filter type 7": "filter type 7"}
        for name, data in cases.items():
            with self.subTest(name):
                with self.assertRaises(ts.PngError) as ctx:
                    ts.decode_png(data, "x.png")
                self.assertIn(expected_words[name], str(ctx.exception))
                self.assertTrue(str(ctx.exception).startswith("x.png: "))
                self.assertNotIn("\n", str(ctx.exception))

    def test_real_depth_png(self):
        path = os.path.join(MOVING_BOX, "left", "depth", "000000.png")
        depth = ts.read_png(path)
        self.assertEqual(depth.shape, (240, 424))
        self.assertEqual(depth.dtype, np.uint16)
        valid = depth[depth > 0]
        self.assertGreater(valid.size, depth.size // 2)
        self.assertGreaterEqual(int(valid.min()), 250)   # depth range 0.25-4 m, in mm
        self.assertLessEqual(int(valid.max()), 4000)
        with open(path, "rb") as f:
            png = f.read()
        self.assertEqual(depth.astype(">u2").tobytes(), reference_unfilter(png))

    def test_real_mask_and_rgb_png(self):
        mask = ts.read_png(os.path.join(MOVING_BOX, "left", "masks", "000000.png"))
        self.assertEqual((mask.shape, mask.dtype), ((240, 424), np.uint8))
        values = set(np.unique(mask).tolist())
        self.assertTrue(values <= {0, 1, 2, 3}, values)
        self.assertIn(0, values)
        self.assertGreaterEqual(len(values), 3)  # the box and at least one more object are visible
        path = os.path.join(MOVING_BOX, "right", "rgb", "000005.png")
        rgb = ts.read_png(path)
        self.assertEqual((rgb.shape, rgb.dtype), ((240, 424, 3), np.uint8))
        with open(path, "rb") as f:
            self.assertEqual(rgb.tobytes(), reference_unfilter(f.read()))

    def test_decode_speed_1280x720(self):
        if not os.path.isfile(BIG_DEPTH):
            self.skipTest(f"{BIG_DEPTH} not present")
        start = time.perf_counter()
        depth = ts.read_png(BIG_DEPTH)
        elapsed = time.perf_counter() - start
        self.assertEqual((depth.shape, depth.dtype), ((720, 1280), np.uint16))
        # the target is well under 1 s; 3 s leaves room for a loaded machine
        self.assertLess(elapsed, 3.0, f"decoding 1280x720 16-bit took {elapsed:.2f} s")


# ------------------------------------------------------------------------------------------

def parse_message(buf: bytes, pos: int = 0):
    """One message -> (dict, next position), read field by field with struct."""
    magic, length = struct.unpack_from("<4sI", buf, pos)
    payload_start = pos + 8
    end = payload_start + length
    p = payload_start
    sequence, count = struct.unpack_from("<QI", buf, p)
    p += 12
    cameras = []
    for _ in range(count):
        index, stamp, width, height, depth_type, mask_type, flags, reserved, scale = \
            struct.unpack_from("<IdIIBBBBd", buf, p)
        p += 32
        cam = dict(index=index, stamp=stamp, width=width, height=height, depth_type=depth_type,
                   mask_type=mask_type, flags=flags, reserved=reserved, scale=scale, pose=None, rgb=None)
        if flags & 1:
            cam["pose"] = np.array(struct.unpack_from("<16d", buf, p)).reshape(4, 4)
            p += 128
        n = width * height
        dsize = {1: 2, 2: 4}[depth_type]
        cam["depth"] = np.frombuffer(buf, {1: "<u2", 2: "<f4"}[depth_type], n, p).reshape(height, width)
        p += n * dsize
        msize = {1: 1, 2: 2}[mask_type]
        cam["mask"] = np.frombuffer(buf, {1: "u1", 2: "<u2"}[mask_type], n, p).reshape(height, width)
        p += n * msize
        if flags & 2:
            cam["rgb"] = np.frombuffer(buf, "u1", n * 3, p).reshape(height, width, 3)
            p += n * 3
        cameras.append(cam)
    return dict(magic=magic, length=length, sequence=sequence, count=count, cameras=cameras,
                consumed=p - payload_start), end


def parse_stream(buf: bytes):
    out, pos = [], 0
    while pos < len(buf):
        msg, pos = parse_message(buf, pos)
        out.append(msg)
    if pos != len(buf):
        raise AssertionError(f"the last message runs past the end ({pos} > {len(buf)})")
    return out


def read_timestamps_csv(folder):
    rows = []
    with open(os.path.join(folder, "timestamps.csv")) as f:
        for line in f:
            if line.strip() and not line.startswith("#") and not line.startswith("frame,"):
                frame, camera, stamp = line.strip().split(",")
                rows.append((frame, camera, float(stamp)))
    return rows


class Encoding(unittest.TestCase):
    def setUp(self):
        rng = _rng()
        self.depth16 = rng.integers(0, 65536, (3, 5)).astype(np.uint16)
        self.depth32 = rng.normal(1.0, 0.2, (4, 2)).astype(np.float32)
        self.depth32[0, 0] = np.nan
        self.mask8 = rng.integers(0, 256, (3, 5)).astype(np.uint8)
        self.mask16 = rng.integers(0, 65536, (4, 2)).astype(np.uint16)
        self.rgb = rng.integers(0, 256, (4, 2, 3)).astype(np.uint8)
        self.pose = np.array([[0, -1, 0, 0.5], [1, 0, 0, -0.25], [0, 0, 1, 0.75], [0, 0, 0, 1]], float)

    def test_every_field(self):
        cams = [
            ts.CameraBlock(index=2, stamp_s=1766221200.125, depth=self.depth16, mask=self.mask8),
            dict(index=0, stamp_s=-3.5, depth=self.depth32, mask=self.mask16, T_base_camera=self.pose,
                 rgb=self.rgb, depth_scale=0.0),
            dict(index=7, stamp_s=0.0, depth=self.depth16, mask=self.mask8, depth_scale=0.0001,
                 T_base_camera=self.pose),
            ts.CameraBlock(index=1, stamp_s=2.0, depth=self.depth32, mask=self.mask16, rgb=self.rgb),
        ]
        buf = ts.encode_frame_set(123456789012, cams)
        msg, end = parse_message(buf)
        self.assertEqual(end, len(buf))
        self.assertEqual(msg["magic"], b"TGI1")
        self.assertEqual(msg["length"], len(buf) - 8)
        self.assertEqual(msg["consumed"], msg["length"])  # the payload is consumed exactly
        self.assertEqual(msg["sequence"], 123456789012)
        self.assertEqual(msg["count"], 4)
        c = msg["cameras"]
        # camera 0: uint16 depth, uint8 ids, no pose, no colour, scale 0
        self.assertEqual((c[0]["index"], c[0]["stamp"], c[0]["width"], c[0]["height"]), (2, 1766221200.125, 5, 3))
        self.assertEqual((c[0]["depth_type"], c[0]["mask_type"], c[0]["flags"], c[0]["reserved"], c[0]["scale"]),
                         (1, 1, 0, 0, 0.0))
        self.assertIsNone(c[0]["pose"])
        self.assertIsNone(c[0]["rgb"])
        np.testing.assert_array_equal(c[0]["depth"], self.depth16)
        np.testing.assert_array_equal(c[0]["mask"], self.mask8)
        # camera 1: float32 depth (NaN kept), uint16 ids, pose and colour
        self.assertEqual((c[1]["index"], c[1]["stamp"], c[1]["width"], c[1]["height"]), (0, -3.5, 2, 4))
        self.assertEqual((c[1]["depth_type"], c[1]["mask_type"], c[1]["flags"], c[1]["reserved"]), (2, 2, 3, 0))
        np.testing.assert_array_equal(c[1]["pose"], self.pose)
        np.testing.assert_array_equal(c[1]["depth"], self.depth32)  # NaN == NaN here
        self.assertTrue(np.isnan(c[1]["depth"][0, 0]))
        np.testing.assert_array_equal(c[1]["mask"], self.mask16)
        np.testing.assert_array_equal(c[1]["rgb"], self.rgb)
        # camera 2: pose only, own depth scale
        self.assertEqual((c[2]["index"], c[2]["flags"], c[2]["scale"]), (7, 1, 0.0001))
        np.testing.assert_array_equal(c[2]["pose"], self.pose)
        # camera 3: colour only
        self.assertEqual((c[3]["index"], c[3]["flags"]), (1, 2))
        self.assertIsNone(c[3]["pose"])
        np.testing.assert_array_equal(c[3]["rgb"], self.rgb)
        # total length, from the table: 8 + 12 + blocks of 32 + pose 128 + w*h*(depth + ids + rgb)
        expected = 8 + 12 + (32 + 15 * 3) + (32 + 128 + 8 * (4 + 2 + 3)) + (32 + 128 + 15 * 3) + (32 + 8 * (4 + 2 + 3))
        self.assertEqual(len(buf), expected)

    def test_pose_is_row_major(self):
        buf = ts.encode_frame_set(0, [dict(index=0, stamp_s=0, depth=self.depth16, mask=self.mask8,
                                           T_base_camera=self.pose)])
        first_row = struct.unpack_from("<4d", buf, 8 + 12 + 32)
        self.assertEqual(first_row, (0.0, -1.0, 0.0, 0.5))

    def test_little_endian_on_the_wire(self):
        buf = ts.encode_frame_set(1, [dict(index=3, stamp_s=0.5, depth=np.array([[0x0102]], np.uint16),
                                           mask=np.array([[0x0304]], np.uint16))])
        self.assertEqual(buf[:8], b"TGI1" + struct.pack("<I", len(buf) - 8))
        self.assertEqual(buf[8:20], bytes([1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0]))
        self.assertEqual(buf[-4:], bytes([0x02, 0x01, 0x04, 0x03]))

    def test_same_bytes_as_the_cpp_encoder(self):
        """The C++ encodeFrameSet's seed messages (tests/live/testdata/ingest), re-encoded from their fields."""
        folder = os.path.join(ROOT, "tests", "live", "testdata", "ingest")
        files = sorted(f for f in os.listdir(folder) if f.endswith(".bin")) if os.path.isdir(folder) else []
        if not files:
            self.skipTest(f"no seed messages in {folder}")
        for name in files:
            with self.subTest(name):
                with open(os.path.join(folder, name), "rb") as f:
                    data = f.read()
                (msg,) = parse_stream(data)
                cams = [dict(index=c["index"], stamp_s=c["stamp"], depth=c["depth"].astype(c["depth"].dtype.newbyteorder("=")),
                             mask=c["mask"].astype(c["mask"].dtype.newbyteorder("=")), T_base_camera=c["pose"],
                             rgb=c["rgb"], depth_scale=c["scale"]) for c in msg["cameras"]]
                self.assertEqual(ts.encode_frame_set(msg["sequence"], cams), data)

    def test_refusals(self):
        ok = dict(index=0, stamp_s=0.0, depth=self.depth16, mask=self.mask8)
        bad = {
            "no cameras": [],
            "65 cameras": [ok] * 65,
            "float64 depth": [dict(ok, depth=self.depth16.astype(np.float64))],
            "int32 mask": [dict(ok, mask=self.mask8.astype(np.int32))],
            "mask size": [dict(ok, mask=self.mask16)],
            "3-D depth": [dict(ok, depth=self.depth16[:, :, None])],
            "pose shape": [dict(ok, T_base_camera=np.eye(3))],
            "pose bottom row": [dict(ok, T_base_camera=np.ones((4, 4)))],
            "pose NaN": [dict(ok, T_base_camera=np.full((4, 4), np.nan))],
            "pose scaled": [dict(ok, T_base_camera=np.diag([2.0, 2.0, 2.0, 1.0]))],
            "pose mirrored": [dict(ok, T_base_camera=np.diag([1.0, 1.0, -1.0, 1.0]))],
            "rgb size": [dict(ok, rgb=self.rgb)],
            "stamp NaN": [dict(ok, stamp_s=float("nan"))],
            "negative index": [dict(ok, index=-1)],
            "negative scale": [dict(ok, depth_scale=-0.001)],
        }
        for name, cams in bad.items():
            with self.subTest(name):
                with self.assertRaises(ValueError) as ctx:
                    ts.encode_frame_set(0, cams)
                if name in ("pose scaled", "pose mirrored"):
                    self.assertIn("rigid", str(ctx.exception))
        with self.assertRaises(ValueError):
            ts.encode_frame_set(-1, [ok])
        self.assertEqual(len(ts.encode_frame_set(0, [ok] * 64)), 8 + 12 + 64 * (32 + 15 * 3))


# ------------------------------------------------------------------------------------------

def run_tool(*args, timeout=120):
    return subprocess.run([PYTHON, TOOL, *args], capture_output=True, text=True, timeout=timeout)


def make_mini_scene(folder, stamps, masks=True):
    """A one-camera 3x2 scene: frames and stamps from `stamps` (name -> s); returns the depth."""
    os.makedirs(os.path.join(folder, "cam", "depth"))
    frames = list(stamps)
    with open(os.path.join(folder, "scene.yaml"), "w") as f:
        f.write("format: tangent/scene\nversion: 1\nframe: base\ncameras:\n  - name: cam\n"
                "    width: 3\n    height: 2\nframes: [" + ", ".join(f'"{n}"' for n in frames) + "]\n"
                "timestamps: timestamps.csv\n")
    with open(os.path.join(folder, "timestamps.csv"), "w") as f:
        f.write("frame,camera,stamp_s\n" + "".join(f"{n},cam,{t!r}\n" for n, t in stamps.items()))
    depth = np.array([[500, 0, 700], [800, 900, 1000]], np.uint16)
    for n in frames:
        with open(os.path.join(folder, "cam", "depth", n + ".png"), "wb") as f:
            f.write(make_png(depth, 0, 16, [4]))
        if masks:
            os.makedirs(os.path.join(folder, "cam", "masks"), exist_ok=True)
            with open(os.path.join(folder, "cam", "masks", n + ".png"), "wb") as f:
                f.write(make_png(np.array([[0, 1, 1], [2, 0, 0]], np.uint8), 3, 8, [0], palette=[0] * 9))
    return depth


class CommandLine(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="tangent_send_test_")
        cls.addClassCleanup(shutil.rmtree, cls.tmp, ignore_errors=True)  # also when setUpClass fails
        cls.dump = os.path.join(cls.tmp, "moving_box.tgi")
        cls.result = run_tool(MOVING_BOX, "--dump", cls.dump, "--verbose")
        with open(cls.dump, "rb") as f:
            cls.dump_bytes = f.read()

    def test_dump_moving_box(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertEqual(self.result.stderr, "")
        lines = self.result.stdout.splitlines()
        self.assertEqual(len(lines), 19)  # one per frame set and the summary
        self.assertRegex(lines[-1], r"^sent 18 frame sets, [0-9.]+ MB, [0-9.]+ s$")
        messages = parse_stream(self.dump_bytes)
        self.assertEqual(len(messages), 18)
        self.assertEqual([m["sequence"] for m in messages], list(range(18)))
        rows = read_timestamps_csv(MOVING_BOX)
        self.assertEqual(len(rows), 36)
        cameras = ["left", "right"]
        frames = sorted({r[0] for r in rows})
        for frame, camera, stamp in rows:
            msg = messages[frames.index(frame)]
            cam = [c for c in msg["cameras"] if c["index"] == cameras.index(camera)]
            self.assertEqual(len(cam), 1)
            self.assertEqual(cam[0]["stamp"], stamp, (frame, camera))
        for msg in messages:
            self.assertEqual(msg["magic"], b"TGI1")
            self.assertEqual(msg["consumed"], msg["length"])
            self.assertEqual(msg["count"], 2)
            self.assertEqual(sorted(c["index"] for c in msg["cameras"]), [0, 1])
            for c in msg["cameras"]:
                self.assertEqual((c["width"], c["height"], c["depth_type"], c["mask_type"]), (424, 240, 1, 1))
                self.assertEqual((c["flags"], c["reserved"], c["scale"]), (2, 0, 0.0))
        # the pixels are the files' pixels
        m5 = messages[5]["cameras"][1]
        np.testing.assert_array_equal(m5["depth"], ts.read_png(os.path.join(MOVING_BOX, "right", "depth", "000005.png")))
        np.testing.assert_array_equal(m5["mask"], ts.read_png(os.path.join(MOVING_BOX, "right", "masks", "000005.png")))
        np.testing.assert_array_equal(m5["rgb"], ts.read_png(os.path.join(MOVING_BOX, "right", "rgb", "000005.png")))
        self.assertFalse(np.array_equal(messages[0]["cameras"][0]["mask"], messages[17]["cameras"][0]["mask"]),
                         "the box moves: frame 0 and 17 masks should differ")

    def test_frames_time_offset_no_rgb(self):
        out = os.path.join(self.tmp, "part.tgi")
        r = run_tool(MOVING_BOX, "--dump", out, "--frames", "3:6", "--time-offset", "100.5", "--no-rgb")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertRegex(r.stdout, r"^sent 3 frame sets, ")
        with open(out, "rb") as f:
            messages = parse_stream(f.read())
        self.assertEqual([m["sequence"] for m in messages], [3, 4, 5])
        for m in messages:
            for c in m["cameras"]:
                self.assertEqual(c["flags"], 0)
                self.assertAlmostEqual(c["stamp"], 100.5 + m["sequence"] / 15.0, places=9)

    def test_dump_to_stdout(self):
        r = subprocess.run([PYTHON, TOOL, MOVING_BOX, "--dump", "-", "--frames", ":2"], capture_output=True, timeout=60)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual([m["sequence"] for m in parse_stream(r.stdout)], [0, 1])
        self.assertIn(b"sent 2 frame sets", r.stderr)

    def test_help(self):
        r = run_tool("--help")
        self.assertEqual(r.returncode, 0)
        for option in ("--to", "--realtime", "--start-delay", "--frames", "--time-offset",
                       "--connect-timeout", "--verbose", "--dump"):
            self.assertIn(option, r.stdout)

    def assertOneLineError(self, r, *words):
        self.assertEqual(r.returncode, 1, (r.stdout, r.stderr))
        lines = r.stderr.splitlines()
        self.assertEqual(len(lines), 1, r.stderr)
        self.assertTrue(lines[0].startswith("tangent_send: error: "), lines[0])
        for w in words:
            self.assertIn(w, lines[0])

    def test_missing_scene(self):
        missing = os.path.join(self.tmp, "no_such_scene")
        r = run_tool(missing, "--dump", os.path.join(self.tmp, "x.tgi"))
        self.assertOneLineError(r, missing)
        self.assertEqual(r.stdout, "")

    def test_usage_errors(self):
        self.assertOneLineError(run_tool(MOVING_BOX), "--to", "--dump")
        self.assertOneLineError(run_tool(MOVING_BOX, "--dump", "x", "--frames", "40:50"), "selects no frame")
        self.assertOneLineError(run_tool(MOVING_BOX, "--to", "http://x:1"), "tcp://HOST:PORT")

    def test_connection_refused_after_timeout(self):
        with socket.socket() as s:  # a port that was free a moment ago
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        start = time.monotonic()
        r = run_tool(MOVING_BOX, "--to", f"tcp://127.0.0.1:{port}", "--connect-timeout", "0.6")
        elapsed = time.monotonic() - start
        self.assertOneLineError(r, f"tcp://127.0.0.1:{port}", "0.6 s")
        self.assertGreaterEqual(elapsed, 0.6)

    def _scene_copy(self, name):
        folder = os.path.join(self.tmp, name)
        shutil.copytree(MOVING_BOX, folder)
        return folder

    def test_missing_and_corrupt_files(self):
        folder = self._scene_copy("broken")
        os.remove(os.path.join(folder, "right", "masks", "000004.png"))
        r = run_tool(folder, "--dump", os.path.join(self.tmp, "b.tgi"))
        self.assertOneLineError(r, os.path.join("right", "masks", "000004.png"))
        with open(os.path.join(folder, "left", "depth", "000001.png"), "r+b") as f:
            f.seek(60)
            f.write(b"\xff\x00\xff")
        r = run_tool(folder, "--dump", os.path.join(self.tmp, "b.tgi"), "--frames", "0:3")
        self.assertOneLineError(r, os.path.join("left", "depth", "000001.png"), "corrupt")

    def test_camera_order_must_match_scene_yaml(self):
        folder = self._scene_copy("swapped")
        path = os.path.join(folder, "timestamps.csv")
        with open(path) as f:
            lines = f.read().splitlines()
        # right before left in frame 0: right becomes camera 0 by first appearance
        lines[2], lines[3] = lines[3], lines[2]
        with open(path, "w") as f:
            f.write("\n".join(lines) + "\n")
        r = run_tool(folder, "--dump", os.path.join(self.tmp, "s.tgi"))
        self.assertOneLineError(r, "[right, left]", "[left, right]")

    def test_scene_yaml_camera_scan(self):
        text = ("format: tangent/scene\ncameras:\n  - name: left\n    K: [1, 0, 1, 0, 1, 1, 0, 0, 1]\n"
                "  # a comment\n  - width: 4\n    name: \"wrist\"\n  - {name: top, width: 4}\nframes: [a]\n")
        self.assertEqual(ts._scene_yaml_cameras(text), ["left", "wrist", "top"])
        self.assertEqual(ts._scene_yaml_cameras("cameras:\n- name: a\n- name: b\nobjects: []\n"), ["a", "b"])
        self.assertIsNone(ts._scene_yaml_cameras("frame: base\n"))

    def test_timestamps_problems(self):
        cases = {
            "stamp_s: 'nan'": "frame,camera,stamp_s\n0,a,nan\n",
            "no row for frame 1, camera b": "frame,camera,stamp_s\n0,a,0\n0,b,0\n1,a,1\n",
            "is not after": "frame,camera,stamp_s\n0,a,1\n1,a,1\n",
            "header": "frame,cam,stamp\n0,a,0\n",
            "second row": "frame,camera,stamp_s\n0,a,0\n0,a,1\n",
        }
        for words, text in cases.items():
            with self.subTest(words):
                path = os.path.join(self.tmp, "ts.csv")
                with open(path, "w") as f:
                    f.write("# comment\n\n" + text)
                with self.assertRaises(ts.SendError) as ctx:
                    ts.read_timestamps(path)
                self.assertIn(words, str(ctx.exception))

    def test_binary_mask_layouts(self):
        for layout in ("binary", "sam2"):
            with self.subTest(layout):
                folder = os.path.join(self.tmp, "layout_" + layout)
                depth = make_mini_scene(folder, {"f0": 12.5}, masks=False)
                objects = {2: np.array([[0, 1, 1], [0, 0, 0]]), 7: np.array([[0, 0, 255], [255, 0, 0]])}
                for object_id, m in objects.items():
                    if layout == "binary":
                        path = os.path.join(folder, "cam", "masks", "f0", f"{object_id:03d}.png")
                    else:
                        path = os.path.join(folder, "cam", "masks", f"{object_id:03d}", "f0.png")
                    os.makedirs(os.path.dirname(path), exist_ok=True)
                    with open(path, "wb") as f:
                        f.write(make_png(m.astype(np.uint8), 0, 8, [1]))
                out = os.path.join(self.tmp, layout + ".tgi")
                r = run_tool(folder, "--dump", out)
                self.assertEqual(r.returncode, 0, r.stderr)
                with open(out, "rb") as f:
                    (msg,) = parse_stream(f.read())
                cam = msg["cameras"][0]
                self.assertEqual((cam["index"], cam["stamp"], cam["flags"]), (0, 12.5, 0))
                np.testing.assert_array_equal(cam["depth"], depth)
                # the smaller id keeps a pixel claimed by both
                np.testing.assert_array_equal(cam["mask"], [[0, 2, 2], [7, 0, 0]])


class Sockets(unittest.TestCase):
    """The same bytes over TCP and Unix sockets, with a receiver that starts after the sender."""

    @staticmethod
    def _receive(server: socket.socket, into: list):
        try:
            conn, _ = server.accept()
        except OSError:  # timed out or closed: the sender never came
            return
        with conn:
            chunks, arrivals, total = [], [], 0
            while True:
                data = conn.recv(1 << 20)
                if not data:
                    break
                chunks.append(data)
                total += len(data)
                arrivals.append((time.monotonic(), total))
        into.append((b"".join(chunks), arrivals))

    def _expected(self, *args):
        with tempfile.NamedTemporaryFile(suffix=".tgi") as f:
            r = run_tool(MOVING_BOX, "--dump", f.name, *args)
            self.assertEqual(r.returncode, 0, r.stderr)
            return f.read()

    def _serve_late(self, family, address, sender_args, delay=0.5, scene=MOVING_BOX):
        """(bytes received, [(time, bytes so far)], sender's stdout)"""
        proc = subprocess.Popen([PYTHON, TOOL, scene, *sender_args], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True)
        try:
            time.sleep(delay)  # the sender is retrying meanwhile
            server = socket.socket(family, socket.SOCK_STREAM)
            if family == socket.AF_INET:
                server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            server.bind(address)
            server.listen(1)
            server.settimeout(30)
            got: list = []
            with server:
                thread = threading.Thread(target=self._receive, args=(server, got), daemon=True)
                thread.start()
                out, err = proc.communicate(timeout=60)
                self.assertEqual(proc.returncode, 0, err)
                thread.join(30)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        self.assertEqual(len(got), 1, "the receiver got no connection")
        return got[0][0], got[0][1], out

    def test_tcp_with_late_receiver(self):
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            port = s.getsockname()[1]
        data, _, out = self._serve_late(socket.AF_INET, ("127.0.0.1", port),
                                        ["--to", f"tcp://127.0.0.1:{port}", "--connect-timeout", "20"])
        self.assertEqual(data, self._expected())
        self.assertIn("sent 18 frame sets", out)

    def test_unix_moving_box(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "ingest.sock")
            data, _, out = self._serve_late(socket.AF_UNIX, path, ["--to", f"unix://{path}", "--frames", "0:6"],
                                            delay=0.3)
        self.assertEqual(data, self._expected("--frames", "0:6"))
        self.assertRegex(out, r"^sent 6 frame sets, [0-9.]+ MB, [0-9.]+ s$")

    def test_realtime_follows_the_stamps(self):
        stamps = {"a": 100.0, "b": 100.25, "c": 100.75, "d": 101.0}  # tiny images: sending takes no time
        with tempfile.TemporaryDirectory() as d:
            make_mini_scene(os.path.join(d, "scene"), stamps)
            dump = os.path.join(d, "expected.tgi")
            r = run_tool(os.path.join(d, "scene"), "--dump", dump)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(dump, "rb") as f:
                expected = f.read()
            ends, pos = [], 0
            while pos < len(expected):
                pos = parse_message(expected, pos)[1]
                ends.append(pos)
            for realtime in (True, False):
                with self.subTest(realtime=realtime):
                    path = os.path.join(d, f"ingest{int(realtime)}.sock")
                    args = ["--to", f"unix://{path}", "--start-delay", "0.2"] + (["--realtime"] if realtime else [])
                    data, arrivals, out = self._serve_late(socket.AF_UNIX, path, args, delay=0.3,
                                                           scene=os.path.join(d, "scene"))
                    self.assertEqual(data, expected)
                    done = [next(t for t, n in arrivals if n >= end) for end in ends]
                    gaps = np.diff(done)
                    if realtime:  # 0.25, 0.5, 0.25 s apart, as recorded
                        np.testing.assert_allclose(gaps, [0.25, 0.5, 0.25], atol=0.08)
                    else:
                        self.assertLess(done[-1] - done[0], 0.3, gaps)
                    reported = float(out.rsplit(", ", 1)[1].split()[0])
                    self.assertGreaterEqual(reported, 0.2 + (1.0 if realtime else 0.0) - 0.02, out)

if __name__ == "__main__":
    unittest.main()
