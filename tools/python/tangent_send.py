#!/usr/bin/env python3
"""Reference sender for Tangent's live ingest socket (live/README.md#the-ingest-message).

Plays a recorded scene folder (perception/README.md#scene-folder) to `tangent live --ingest ADDRESS`
as length-prefixed `TGI1` messages, one frame set per frame, or writes the messages to a file
(--dump). Python 3.11 standard library + numpy only: the PNG decoder below is our own (zlib + the
five row filters), and scene.yaml is not parsed as YAML (timestamps.csv gives the cameras and
frames; scene.yaml is only scanned to check the camera order).

    tangent_send.py SCENE --to tcp://127.0.0.1:7600 --realtime --verbose
    tangent_send.py SCENE --dump frames.tgi

As a module: decode_png(), read_png(), read_scene(), encode_frame_set(), CameraBlock.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import os
import re
import socket
import struct
import sys
import time
import zlib
from typing import Any, BinaryIO, Iterator, Mapping, Sequence

import numpy as np

PROG = "tangent_send"
MAGIC = b"TGI1"
MAX_CAMERAS = 64
DEPTH_UINT16, DEPTH_FLOAT32 = 1, 2
MASK_UINT8, MASK_UINT16 = 1, 2
FLAG_POSE, FLAG_RGB = 1, 2
# u32 index, f64 stamp, u32 width, u32 height, u8 depth type, u8 mask type, u8 flags, u8 reserved,
# f64 depth scale: 32 bytes
_BLOCK_HEAD = struct.Struct("<IdIIBBBBd")
_PAYLOAD_HEAD = struct.Struct("<QI")
_MESSAGE_HEAD = struct.Struct("<4sI")
_MAX_U32 = 0xFFFFFFFF


class SendError(Exception):
    """Anything the command line reports as `tangent_send: error: ...`."""


class PngError(SendError):
    """A PNG that cannot be decoded (corrupt, truncated, or a kind the decoder does not handle)."""


# --------------------------------------------------------------------------------------------
# PNG decoding

_PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
# colour type -> (channels, name)
_COLOUR_TYPES = {0: (1, "grey"), 2: (3, "RGB"), 3: (1, "palette"), 4: (2, "grey+alpha"), 6: (4, "RGBA")}
# what this decoder handles: (colour type, bit depth)
_SUPPORTED = {(0, 8), (0, 16), (2, 8), (3, 8), (4, 8), (6, 8)}


@dataclasses.dataclass(frozen=True)
class PngHeader:
    width: int
    height: int
    bit_depth: int
    colour_type: int
    interlace: int

    @property
    def kind(self) -> str:
        return _COLOUR_TYPES.get(self.colour_type, (0, f"colour type {self.colour_type}"))[1]


def _chunks(data: bytes, where: str) -> Iterator[tuple[bytes, bytes]]:
    if data[:8] != _PNG_SIGNATURE:
        raise PngError(f"{where}: not a PNG file (bad signature)")
    pos = 8
    while True:
        if pos + 8 > len(data):
            raise PngError(f"{where}: truncated PNG (no IEND chunk)")
        length, ctype = struct.unpack_from(">I4s", data, pos)
        end = pos + 8 + length
        if end + 4 > len(data):
            raise PngError(f"{where}: truncated PNG (chunk {ctype!r} at byte {pos} runs past the end)")
        body = data[pos + 8:end]
        (crc,) = struct.unpack_from(">I", data, end)
        if zlib.crc32(ctype + body) != crc:
            raise PngError(f"{where}: corrupt PNG (CRC mismatch in chunk {ctype.decode('latin-1')!r} at byte {pos})")
        yield ctype, body
        if ctype == b"IEND":
            return
        pos = end + 4


def read_png_header(data: bytes, where: str = "PNG") -> PngHeader:
    """The IHDR of a PNG file's bytes."""
    for ctype, body in _chunks(data, where):
        if ctype != b"IHDR" or len(body) != 13:
            raise PngError(f"{where}: corrupt PNG (first chunk is not a 13-byte IHDR)")
        w, h, depth, colour, compression, filt, interlace = struct.unpack(">IIBBBBB", body)
        if compression != 0 or filt != 0:
            raise PngError(f"{where}: unknown PNG compression/filter method {compression}/{filt}")
        if w == 0 or h == 0:
            raise PngError(f"{where}: PNG has zero size {w}x{h}")
        return PngHeader(w, h, depth, colour, interlace)
    raise PngError(f"{where}: corrupt PNG (no IHDR)")  # pragma: no cover  (_chunks ends at IEND)


def _unfilter_wavefront(filtered: np.ndarray, types: np.ndarray, above: np.ndarray) -> np.ndarray:
    """Reconstructs rows with any filter types, Average and Paeth included, vectorised.

    filtered: (n, W, bpp) uint8, types: (n,), above: (W, bpp) uint8, the reconstructed row before
    the first one (zeros for the image's first row). Pixel (i, c) needs its left (i, c-1), upper
    (i-1, c) and upper-left (i-1, c-1) neighbours, all on earlier anti-diagonals i + c, so a whole
    anti-diagonal is reconstructed at once: n + W - 1 numpy steps instead of n x W python steps.
    The rows are skewed so that a diagonal is contiguous: S[i + c + 2, i + 1] = pixel (i, c);
    S[c + 1, 0] holds `above`; the untouched zeros are the ones PNG puts left of column 0.
    """
    n, w, bpp = filtered.shape
    rows = np.arange(n)[:, None]
    cols = np.arange(w)[None, :]
    diag = rows + cols + 2
    x = np.zeros((n + w + 2, n, bpp), np.int16)
    x[diag, rows] = filtered
    s = np.zeros((n + w + 2, n + 1, bpp), np.int16)
    s[1:w + 1, 0] = above
    t = types[:, None]
    sub = (t == 1).astype(np.int16)
    up = (t == 2).astype(np.int16)
    avg = t == 3
    paeth = t == 4
    for k in range(n + w - 1):
        lo, hi = max(0, k - w + 1), min(n, k + 1)
        a = s[k + 1, lo + 1:hi + 1]  # left
        b = s[k + 1, lo:hi]          # up
        c = s[k, lo:hi]              # upper left
        pred = a * sub[lo:hi]
        pred += b * up[lo:hi]
        ab = a + b
        np.copyto(pred, ab >> 1, where=avg[lo:hi])
        # Paeth (PNG spec 9.4): p = a + b - c; pa = |p - a| = |b - c|, pb = |a - c|, pc = |p - c|
        bc = b - c
        ac = a - c
        pa = np.abs(bc)
        pb = np.abs(ac)
        pc = np.abs(bc + ac)
        pick = np.where(pb <= pc, b, c)
        np.copyto(pick, a, where=(pa <= pb) & (pa <= pc))
        np.copyto(pred, pick, where=paeth[lo:hi])
        pred += x[k + 2, lo:hi]
        np.bitwise_and(pred, 0xFF, out=s[k + 2, lo + 1:hi + 1])
    return s[diag, rows + 1].astype(np.uint8)


def _unfilter(raw: bytes, header: PngHeader, where: str) -> np.ndarray:
    """The filtered scanlines -> (H, W, bpp) uint8 reconstructed bytes."""
    channels = _COLOUR_TYPES[header.colour_type][0]
    bpp = channels * header.bit_depth // 8
    w, h = header.width, header.height
    stride = 1 + w * bpp
    if len(raw) < h * stride:
        raise PngError(f"{where}: truncated PNG image data ({len(raw)} bytes, {h * stride} expected)")
    lines = np.frombuffer(raw, np.uint8, h * stride).reshape(h, stride)
    types = lines[:, 0].copy()
    if types.max() > 4:
        row = int(np.argmax(types > 4))
        raise PngError(f"{where}: corrupt PNG (row {row} has filter type {types[row]})")
    filtered = lines[:, 1:].reshape(h, w, bpp)
    out = np.empty((h, w, bpp), np.uint8)
    hard = np.flatnonzero(types >= 3)  # Average and Paeth: sequential along the row
    first, last = (int(hard[0]), int(hard[-1]) + 1) if hard.size else (h, h)

    def easy_rows(r0: int, r1: int) -> None:
        for r in range(r0, r1):
            x = filtered[r]
            kind = types[r]
            if kind == 0:
                out[r] = x
            elif kind == 1:  # Sub: running sum along the row, per byte of the pixel, mod 256
                np.cumsum(x, axis=0, dtype=np.uint8, out=out[r])
            else:  # Up
                if r == 0:
                    out[r] = x
                else:
                    np.add(x, out[r - 1], out=out[r])  # uint8 wraps mod 256

    easy_rows(0, first)
    if first < last:
        above = out[first - 1] if first > 0 else np.zeros((w, bpp), np.uint8)
        out[first:last] = _unfilter_wavefront(filtered[first:last], types[first:last], above)
    easy_rows(last, h)
    return out


def decode_png(data: bytes, where: str = "PNG") -> np.ndarray:
    """Decodes a PNG file's bytes.

    8/16-bit grey -> (H, W) uint8/uint16; 8-bit palette -> (H, W) uint8 palette indices (not
    colours); 8-bit RGB -> (H, W, 3) uint8; 8-bit RGBA -> (H, W, 3) uint8 (alpha dropped);
    8-bit grey+alpha -> (H, W) uint8. Interlaced images and other bit depths raise PngError.
    """
    header = read_png_header(data, where)
    if header.colour_type not in _COLOUR_TYPES:
        raise PngError(f"{where}: invalid PNG colour type {header.colour_type}")
    if header.interlace != 0:
        raise PngError(f"{where}: interlaced (Adam7) PNG is not supported; save it non-interlaced")
    if (header.colour_type, header.bit_depth) not in _SUPPORTED:
        raise PngError(f"{where}: {header.bit_depth}-bit {header.kind} PNG is not supported "
                       "(only 8/16-bit grey, 8-bit palette, 8-bit RGB/RGBA/grey+alpha)")
    idat = b"".join(body for ctype, body in _chunks(data, where) if ctype == b"IDAT")
    if not idat:
        raise PngError(f"{where}: PNG has no image data (IDAT)")
    try:
        raw = zlib.decompress(idat)
    except zlib.error as e:
        raise PngError(f"{where}: corrupt PNG image data ({e})") from None
    px = _unfilter(raw, header, where)
    h, w = header.height, header.width
    if header.bit_depth == 16:
        return px.reshape(h, w * 2).view(">u2").astype(np.uint16)
    if header.colour_type in (0, 3):
        return px.reshape(h, w)
    if header.colour_type == 4:
        return np.ascontiguousarray(px[:, :, 0])
    if header.colour_type == 6:
        return np.ascontiguousarray(px[:, :, :3])
    return px  # RGB


def read_png(path: str) -> np.ndarray:
    """decode_png of a file; errors name the path."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise SendError(f"{path}: cannot read ({e.strerror or e})") from None
    return decode_png(data, path)


def read_png_kind(path: str) -> tuple[np.ndarray, PngHeader]:
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise SendError(f"{path}: cannot read ({e.strerror or e})") from None
    return decode_png(data, path), read_png_header(data, path)


# --------------------------------------------------------------------------------------------
# The ingest message


@dataclasses.dataclass
class CameraBlock:
    """One camera of a frame set (live/README.md, "A camera block")."""
    index: int
    stamp_s: float
    depth: np.ndarray                      # (H, W) uint16 (x depth_scale) or float32 metres
    mask: np.ndarray                       # (H, W) uint8 or uint16 instance ids
    T_base_camera: np.ndarray | None = None  # 4x4, camera -> base; None: the scene's
    rgb: np.ndarray | None = None          # (H, W, 3) uint8
    depth_scale: float = 0.0               # m per uint16 unit; 0 = the scene camera's


def _get(camera: Any, key: str, default: Any = None) -> Any:
    if isinstance(camera, Mapping):
        return camera.get(key, default)
    return getattr(camera, key, default)


def encode_camera_block(camera: Any, position: int = 0) -> bytes:
    """The bytes of one camera block; `camera` is a CameraBlock, a dict or any object with its fields."""
    what = f"camera {position}"
    index = _get(camera, "index")
    if index is None or not (0 <= int(index) <= _MAX_U32) or int(index) != index:
        raise ValueError(f"{what}: index {index!r} is not an unsigned 32-bit integer")
    index = int(index)
    what = f"camera {position} (index {index})"
    stamp = float(_get(camera, "stamp_s"))
    if not math.isfinite(stamp):
        raise ValueError(f"{what}: capture time {stamp} is not finite")
    depth = np.asarray(_get(camera, "depth"))
    mask = np.asarray(_get(camera, "mask"))
    if depth.ndim != 2:
        raise ValueError(f"{what}: depth must be a 2-D (height, width) array, not shape {depth.shape}")
    h, w = depth.shape
    if h == 0 or w == 0 or h > _MAX_U32 or w > _MAX_U32:
        raise ValueError(f"{what}: depth size {w}x{h} is out of range")
    if depth.dtype == np.uint16:
        depth_type, depth_bytes = DEPTH_UINT16, depth.astype("<u2").tobytes()
    elif depth.dtype == np.float32:
        depth_type, depth_bytes = DEPTH_FLOAT32, depth.astype("<f4").tobytes()
    else:
        raise ValueError(f"{what}: depth dtype {depth.dtype} is not uint16 or float32")
    if mask.shape != (h, w):
        raise ValueError(f"{what}: mask shape {mask.shape} is not the depth's {(h, w)}")
    if mask.dtype == np.uint8:
        mask_type, mask_bytes = MASK_UINT8, mask.tobytes()
    elif mask.dtype == np.uint16:
        mask_type, mask_bytes = MASK_UINT16, mask.astype("<u2").tobytes()
    else:
        raise ValueError(f"{what}: mask dtype {mask.dtype} is not uint8 or uint16")
    scale = float(_get(camera, "depth_scale", 0.0) or 0.0)
    if not math.isfinite(scale) or scale < 0:
        raise ValueError(f"{what}: depth scale {scale} must be finite and >= 0 (0 = the scene's)")
    flags = 0
    tail = [depth_bytes, mask_bytes]
    pose = _get(camera, "T_base_camera")
    if pose is not None:
        pose = np.asarray(pose, np.float64)
        if pose.shape != (4, 4):
            raise ValueError(f"{what}: T_base_camera must be 4x4, not shape {pose.shape}")
        if not np.all(np.isfinite(pose)):
            raise ValueError(f"{what}: T_base_camera has a NaN or infinite entry")
        if np.abs(pose[3] - [0.0, 0.0, 0.0, 1.0]).max() > 1e-9:
            raise ValueError(f"{what}: T_base_camera bottom row {pose[3].tolist()} is not [0, 0, 0, 1]")
        rot = pose[:3, :3]  # the receiver refuses what is not a rigid transform (ingest.cpp)
        if np.abs(rot.T @ rot - np.eye(3)).max() > 1e-6 or not np.linalg.det(rot) > 0:
            raise ValueError(f"{what}: T_base_camera is not a rigid transform (its rotation is not orthonormal "
                             "with determinant +1)")
        flags |= FLAG_POSE
        tail.insert(0, pose.astype("<f8").tobytes())  # row-major (C order)
    rgb = _get(camera, "rgb")
    if rgb is not None:
        rgb = np.asarray(rgb)
        if rgb.shape != (h, w, 3) or rgb.dtype != np.uint8:
            raise ValueError(f"{what}: rgb must be a ({h}, {w}, 3) uint8 array, not {rgb.shape} {rgb.dtype}")
        flags |= FLAG_RGB
        tail.append(rgb.tobytes())
    head = _BLOCK_HEAD.pack(index, stamp, w, h, depth_type, mask_type, flags, 0, scale)
    return head + b"".join(tail)


def encode_payload(sequence: int, cameras: Sequence[Any]) -> bytes:
    if not (0 <= int(sequence) < 1 << 64) or int(sequence) != sequence:
        raise ValueError(f"sequence {sequence!r} is not an unsigned 64-bit integer")
    if not (1 <= len(cameras) <= MAX_CAMERAS):
        raise ValueError(f"a frame set has 1..{MAX_CAMERAS} cameras, not {len(cameras)}")
    blocks = [encode_camera_block(cam, i) for i, cam in enumerate(cameras)]
    return _PAYLOAD_HEAD.pack(int(sequence), len(cameras)) + b"".join(blocks)


def encode_frame_set(sequence: int, cameras: Sequence[Any]) -> bytes:
    """One whole ingest message (header + payload) for a frame set, exactly as live/README.md says."""
    payload = encode_payload(sequence, cameras)
    if len(payload) > _MAX_U32:
        raise ValueError(f"payload of {len(payload)} bytes does not fit the u32 length")
    return _MESSAGE_HEAD.pack(MAGIC, len(payload)) + payload


# --------------------------------------------------------------------------------------------
# Scene folders


@dataclasses.dataclass
class Scene:
    folder: str
    cameras: list[str]                      # index = position
    frames: list[str]                       # in recorded order
    stamps: dict[tuple[str, str], float]    # (frame, camera) -> stamp_s


def _scene_yaml_cameras(text: str) -> list[str] | None:
    """Camera names, in order, from a minimal scan of scene.yaml's top-level `cameras:` list.

    Not a YAML parser: it finds the `cameras:` key at column 0, takes the list items at the first
    item's indentation until the next top-level key, and reads each item's `name:` (on the `- ` line,
    `- {name: X, ...}`, or a key line of the item). None if there is no block list to scan.
    """
    lines = text.splitlines()
    start = next((i for i, l in enumerate(lines) if re.match(r"cameras:\s*(#.*)?$", l)), None)
    if start is None:
        return None
    names: list[str] = []
    item_indent: int | None = None
    in_item = False
    for line in lines[start + 1:]:
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        indent = len(line) - len(line.lstrip(" "))
        stripped = line.strip()
        if indent == 0 and not stripped.startswith("-"):
            break  # next top-level key
        if stripped.startswith("- ") or stripped == "-":
            if item_indent is None:
                item_indent = indent
            if indent == item_indent:
                rest = stripped[1:].strip()
                m = re.match(r"\{?\s*name:\s*([^,}#]+)", rest) or re.search(r"[{,]\s*name:\s*([^,}#]+)", rest)
                if m:
                    names.append(m.group(1).strip().strip("'\""))
                    in_item = False
                else:
                    in_item = True
                continue
        if in_item and item_indent is not None and indent == item_indent + 2:
            m = re.match(r"name:\s*([^#]+)", stripped)
            if m:
                names.append(m.group(1).strip().strip("'\""))
                in_item = False
    return names if item_indent is not None else None


def _scene_yaml_timestamps(text: str) -> str | None:
    m = re.search(r"^timestamps:\s*(['\"]?)([^'\"#\n]+?)\1\s*(#.*)?$", text, re.M)
    return m.group(2).strip() if m else None


def _scene_yaml_frames(text: str) -> list[str] | None:
    """`frames:` when written as a one-line flow list (as tangent writes it), else None."""
    m = re.search(r"^frames:\s*\[(.*)\]\s*(#.*)?$", text, re.M)
    if not m:
        return None
    return [f.strip().strip("'\"") for f in m.group(1).split(",") if f.strip()]


def read_timestamps(path: str) -> tuple[list[str], list[str], dict[tuple[str, str], float]]:
    """timestamps.csv -> (cameras in order of first appearance, frames in order of first
    appearance, stamps). Every frame needs one row per camera; each camera's stamps increase."""
    name = os.path.basename(path)
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise SendError(f"{path}: cannot read ({e.strerror or e})") from None
    cameras: list[str] = []
    frames: list[str] = []
    stamps: dict[tuple[str, str], float] = {}
    header_seen = False
    for lineno, line in enumerate(text.splitlines(), 1):
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        cells = [c.strip() for c in s.split(",")]
        if not header_seen:
            if cells != ["frame", "camera", "stamp_s"]:
                raise SendError(f"{name}:{lineno}:1: the header must be 'frame,camera,stamp_s', not '{s}'")
            header_seen = True
            continue
        if len(cells) != 3:
            raise SendError(f"{name}:{lineno}:1: expected 3 columns (frame,camera,stamp_s), got {len(cells)}")
        frame, camera, stamp_text = cells
        if not frame or not camera:
            raise SendError(f"{name}:{lineno}:1: empty frame or camera name")
        try:
            stamp = float(stamp_text)
        except ValueError:
            stamp = math.nan
        if not math.isfinite(stamp):
            raise SendError(f"{name}:{lineno}: stamp_s: '{stamp_text}' is not a finite number of seconds")
        if (frame, camera) in stamps:
            raise SendError(f"{name}:{lineno}: a second row for frame {frame}, camera {camera}")
        stamps[(frame, camera)] = stamp
        if camera not in cameras:
            cameras.append(camera)
        if frame not in frames:
            frames.append(frame)
    if not header_seen:
        raise SendError(f"{name}: no header 'frame,camera,stamp_s'")
    if not stamps:
        raise SendError(f"{name}: no rows")
    for frame in frames:
        for camera in cameras:
            if (frame, camera) not in stamps:
                raise SendError(f"{name}: no row for frame {frame}, camera {camera}")
    for camera in cameras:
        for before, after in zip(frames, frames[1:]):
            if not stamps[(after, camera)] > stamps[(before, camera)]:
                raise SendError(f"{name}: camera {camera}: stamp of frame {after} "
                                f"({stamps[(after, camera)]}) is not after frame {before}'s")
    return cameras, frames, stamps


def read_scene(folder: str) -> Scene:
    """The cameras, frames and stamps of a scene folder (or its scene.yaml)."""
    if os.path.isfile(folder) and os.path.basename(folder).endswith((".yaml", ".yml")):
        yaml_path, folder = folder, os.path.dirname(folder) or "."
    else:
        yaml_path = os.path.join(folder, "scene.yaml")
    if not os.path.isdir(folder):
        raise SendError(f"{folder}: no such scene folder")
    try:
        with open(yaml_path, encoding="utf-8") as f:
            yaml_text = f.read()
    except OSError as e:
        raise SendError(f"{yaml_path}: cannot read ({e.strerror or e})") from None
    ts_name = _scene_yaml_timestamps(yaml_text) or "timestamps.csv"
    ts_path = os.path.join(folder, ts_name)
    if not os.path.isfile(ts_path):
        raise SendError(f"{ts_path}: no timestamps file; the sender needs one to know the frames, "
                        "cameras and capture times (render with frame_rate, or write it)")
    cameras, frames, stamps = read_timestamps(ts_path)
    yaml_cameras = _scene_yaml_cameras(yaml_text)
    if yaml_cameras is None:
        raise SendError(f"{yaml_path}: no 'cameras:' list with '- name:' items found")
    if yaml_cameras != cameras:
        raise SendError(f"{ts_name} lists the cameras as [{', '.join(cameras)}] (in order of first "
                        f"appearance) but scene.yaml as [{', '.join(yaml_cameras)}]: the camera index "
                        "would be wrong; write timestamps.csv frame by frame in scene camera order")
    yaml_frames = _scene_yaml_frames(yaml_text)
    if yaml_frames is not None and yaml_frames != frames:
        raise SendError(f"{ts_name} has the frames [{', '.join(frames[:4])}{', ...' if len(frames) > 4 else ''}] "
                        f"({len(frames)}) but scene.yaml [{', '.join(yaml_frames[:4])}"
                        f"{', ...' if len(yaml_frames) > 4 else ''}] ({len(yaml_frames)})")
    return Scene(folder, cameras, frames, stamps)


def _mask_files(folder: str, camera: str, frame: str) -> tuple[str, list[tuple[int, str]]]:
    """(layout, [(id, path)]) of one view's masks; the id-map layout has id -1."""
    masks = os.path.join(folder, camera, "masks")
    single = os.path.join(masks, frame + ".png")
    if os.path.isfile(single):
        return "id map", [(-1, single)]
    per_frame = os.path.join(masks, frame)
    if os.path.isdir(per_frame):
        files = [(int(n[:-4]), os.path.join(per_frame, n)) for n in os.listdir(per_frame)
                 if n.endswith(".png") and n[:-4].isdigit()]
        if files:
            return "binary", sorted(files)
    if os.path.isdir(masks):
        files = [(int(d), os.path.join(masks, d, frame + ".png")) for d in os.listdir(masks)
                 if d.isdigit() and os.path.isfile(os.path.join(masks, d, frame + ".png"))]
        if files:
            return "sam2", sorted(files)
    raise SendError(f"{single}: no mask for camera {camera}, frame {frame} (also no "
                    f"masks/{frame}/<id>.png nor masks/<id>/{frame}.png)")


def check_scene_files(scene: Scene, frames: Sequence[str]) -> None:
    """Every depth and mask file exists (before anything is sent); the first missing one is the error."""
    for frame in frames:
        for camera in scene.cameras:
            depth = os.path.join(scene.folder, camera, "depth", frame + ".png")
            if not os.path.isfile(depth):
                for ext in (".tif", ".tiff"):
                    if os.path.isfile(os.path.join(scene.folder, camera, "depth", frame + ext)):
                        raise SendError(f"{depth[:-4] + ext}: float TIFF depth is not supported by the sender yet")
                raise SendError(f"{depth}: no depth image for camera {camera}, frame {frame}")
            _mask_files(scene.folder, camera, frame)


def read_mask(folder: str, camera: str, frame: str) -> np.ndarray:
    layout, files = _mask_files(folder, camera, frame)
    if layout == "id map":
        mask, header = read_png_kind(files[0][1])
        if mask.ndim != 2 or header.colour_type not in (0, 3):
            raise SendError(f"{files[0][1]}: a {header.kind} mask is refused: a colour cannot be turned "
                            "into an id (use a palette or grey PNG)")
        return mask
    # per-object binary masks, merged in increasing id order (a pixel claimed twice keeps the smaller id)
    ids = [i for i, _ in files]
    if ids[-1] > 65535:
        raise SendError(f"{files[-1][1]}: object id {ids[-1]} is above 65535")
    out = None
    for object_id, path in files:
        img, header = read_png_kind(path)
        if img.ndim != 2:
            raise SendError(f"{path}: a {header.kind} binary mask is refused (use grey or palette)")
        if out is None:
            out = np.zeros(img.shape, np.uint8 if ids[-1] <= 255 else np.uint16)
        elif img.shape != out.shape:
            raise SendError(f"{path}: size {img.shape[1]}x{img.shape[0]} differs from the other masks' "
                            f"{out.shape[1]}x{out.shape[0]}")
        out[(img != 0) & (out == 0)] = object_id
    return out


def read_view(scene: Scene, frame: str, camera: str, index: int, *, time_offset: float = 0.0,
              with_rgb: bool = True) -> CameraBlock:
    """One camera of one frame as a CameraBlock (depth uint16 in the scene's depth_scale)."""
    base = os.path.join(scene.folder, camera)
    depth_path = os.path.join(base, "depth", frame + ".png")
    depth, header = read_png_kind(depth_path)
    if depth.dtype != np.uint16 or depth.ndim != 2:
        raise SendError(f"{depth_path}: depth must be a 16-bit grey PNG, not {header.bit_depth}-bit {header.kind}")
    mask = read_mask(scene.folder, camera, frame)
    if mask.shape != depth.shape:
        raise SendError(f"{camera}/masks/{frame}: mask size {mask.shape[1]}x{mask.shape[0]} is not "
                        f"the depth's {depth.shape[1]}x{depth.shape[0]}")
    rgb = None
    rgb_path = os.path.join(base, "rgb", frame + ".png")
    if with_rgb and os.path.isfile(rgb_path):
        rgb = read_png(rgb_path)
        if rgb.ndim == 2:  # grey -> grey RGB
            rgb = np.repeat(rgb[:, :, None], 3, axis=2) if rgb.dtype == np.uint8 else None
        if rgb is not None and rgb.shape[:2] != depth.shape:
            raise SendError(f"{rgb_path}: size {rgb.shape[1]}x{rgb.shape[0]} is not the depth's "
                            f"{depth.shape[1]}x{depth.shape[0]}")
    return CameraBlock(index=index, stamp_s=scene.stamps[(frame, camera)] + time_offset,
                       depth=depth, mask=mask, rgb=rgb, depth_scale=0.0)


# --------------------------------------------------------------------------------------------
# Sending


def parse_address(address: str) -> tuple[int, Any]:
    """tcp://HOST:PORT or unix:///PATH -> (family, sockaddr)."""
    if address.startswith("tcp://"):
        rest = address[len("tcp://"):]
        host, sep, port = rest.rpartition(":")
        if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
            raise SendError(f"{address}: expected tcp://HOST:PORT with a port in 1..65535")
        return socket.AF_INET, (host.strip("[]"), int(port))
    if address.startswith("unix://"):
        path = address[len("unix://"):]
        if not path:
            raise SendError(f"{address}: expected unix:///PATH")
        return socket.AF_UNIX, path
    raise SendError(f"{address}: the address must be tcp://HOST:PORT or unix:///PATH")


def connect(address: str, timeout_s: float) -> socket.socket:
    """Connects, retrying until timeout_s (the receiver may start later)."""
    family, where = parse_address(address)
    deadline = time.monotonic() + max(0.0, timeout_s)
    last: OSError | None = None
    while True:
        try:
            if family == socket.AF_UNIX:
                sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
                try:
                    sock.settimeout(max(0.1, deadline - time.monotonic()))
                    sock.connect(where)
                except BaseException:
                    sock.close()
                    raise
            else:
                sock = socket.create_connection(where, timeout=max(0.1, deadline - time.monotonic()))
                sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            sock.settimeout(None)
            return sock
        except socket.gaierror as e:
            raise SendError(f"{address}: cannot resolve host ({e.strerror or e})") from None
        except OSError as e:
            last = e
        if time.monotonic() >= deadline:
            reason = last.strerror if last is not None and last.strerror else str(last)
            raise SendError(f"{address}: cannot connect within {timeout_s:g} s ({reason})")
        time.sleep(min(0.1, max(0.0, deadline - time.monotonic())))


def parse_frames(spec: str | None, count: int) -> range:
    """--frames A:B: frame indices A..B-1 (either side may be left out; negative counts from the end)."""
    if spec is None:
        return range(count)
    m = re.fullmatch(r"\s*(-?\d*)\s*:\s*(-?\d*)\s*", spec)
    if not m:
        if re.fullmatch(r"\s*-?\d+\s*", spec):  # a single frame index
            i = int(spec)
            r = range(count)[i:i + 1 if i != -1 else None]
        else:
            raise SendError(f"--frames '{spec}': expected A:B (frame indices, B excluded)")
    else:
        a = int(m.group(1)) if m.group(1) else None
        b = int(m.group(2)) if m.group(2) else None
        r = range(count)[a:b]
    if len(r) == 0:
        raise SendError(f"--frames '{spec}' selects no frame (the scene has {count}, indices 0..{count - 1})")
    return r


def frame_views(scene: Scene, indices: Sequence[int], *, time_offset: float = 0.0,
                with_rgb: bool = True) -> Iterator[tuple[int, str, list[CameraBlock]]]:
    """(frame index, frame name, camera blocks) for each selected frame, decoded lazily."""
    for f in indices:
        frame = scene.frames[f]
        yield f, frame, [read_view(scene, frame, cam, i, time_offset=time_offset, with_rgb=with_rgb)
                         for i, cam in enumerate(scene.cameras)]


def frame_messages(scene: Scene, indices: Sequence[int], *, time_offset: float = 0.0,
                   with_rgb: bool = True) -> Iterator[tuple[int, str, float, bytes]]:
    """(frame index, frame name, earliest stamp, message) for each selected frame, lazily."""
    for f, frame, views in frame_views(scene, indices, time_offset=time_offset, with_rgb=with_rgb):
        yield f, frame, min(v.stamp_s for v in views), encode_frame_set(f, views)


class _ArgumentParser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit code 1, like every other error
        sys.stderr.write(f"{PROG}: error: {message} (see --help)\n")
        sys.exit(1)


def build_parser() -> argparse.ArgumentParser:
    p = _ArgumentParser(
        prog="tangent_send.py",
        description="Plays a recorded scene folder to `tangent live --ingest ADDRESS` as TGI1 ingest "
                    "messages (live/README.md#the-ingest-message): frame set f carries sequence f and "
                    "every camera's depth (uint16, the scene's depth_scale), instance ids and colour "
                    "(when <camera>/rgb/<frame>.png exists), stamped with timestamps.csv.",
        epilog="Exit code 0 on success, 1 on any error (one line on stderr).")
    p.add_argument("scene", metavar="SCENE_FOLDER", help="a scene folder (or its scene.yaml) with timestamps.csv")
    out = p.add_mutually_exclusive_group(required=True)
    out.add_argument("--to", metavar="ADDRESS", help="tcp://HOST:PORT or unix:///PATH of the receiver")
    out.add_argument("--dump", metavar="FILE", help="write the messages to FILE ('-': stdout) instead of a socket")
    p.add_argument("--realtime", action="store_true",
                   help="send at the recorded rate (timestamps.csv), else as fast as possible")
    p.add_argument("--start-delay", type=float, default=0.0, metavar="S",
                   help="wait S seconds after connecting before the first frame set (default 0)")
    p.add_argument("--frames", metavar="A:B",
                   help="send only frame indices A..B-1 (Python slice; either side optional); "
                        "sequences stay the frame indices")
    p.add_argument("--time-offset", type=float, default=0.0, metavar="S",
                   help="add S seconds to every capture time (e.g. to move it onto the control clock)")
    p.add_argument("--stamp-now", action="store_true",
                   help="with --realtime: stamp every frame set on this machine's Unix clock as it is sent "
                        "(the first 50 ms from now, then at the recorded spacing), as a live camera would; "
                        "tangent live --ingest reads capture times as Unix time")
    p.add_argument("--connect-timeout", type=float, default=10.0, metavar="S",
                   help="keep retrying the connection for S seconds (default 10)")
    p.add_argument("--no-rgb", action="store_true", help="do not send the colour images")
    p.add_argument("--verbose", "-v", action="store_true", help="one line per frame set")
    return p


def run(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    for name in ("start_delay", "time_offset", "connect_timeout"):
        value = getattr(args, name)
        if not math.isfinite(value) or (name != "time_offset" and value < 0):
            raise SendError(f"--{name.replace('_', '-')} {value}: must be a finite number"
                            f"{'' if name == 'time_offset' else ' >= 0'}")
    if args.stamp_now and not args.realtime:
        raise SendError("--stamp-now needs --realtime")
    scene = read_scene(args.scene)
    indices = parse_frames(args.frames, len(scene.frames))
    check_scene_files(scene, [scene.frames[f] for f in indices])
    log = sys.stderr if args.dump == "-" else sys.stdout

    sink: BinaryIO
    sock: socket.socket | None = None
    if args.dump is not None:
        if args.dump == "-":
            sink = sys.stdout.buffer
        else:
            try:
                sink = open(args.dump, "wb")
            except OSError as e:
                raise SendError(f"{args.dump}: cannot write ({e.strerror or e})") from None
        send = sink.write
        target = args.dump
    else:
        sock = connect(args.to, args.connect_timeout)
        send = sock.sendall
        target = args.to
    count = total = 0
    started = time.monotonic()
    try:
        if args.start_delay > 0:
            time.sleep(args.start_delay)
        t0_wall = time.monotonic()
        t0_stamp = None
        time_offset = args.time_offset
        if args.stamp_now:
            # the recorded times moved onto the Unix clock, the first set due 50 ms from now (its
            # decoding takes about that long); each set is then sent when its stamp comes
            first = min(scene.stamps[(scene.frames[indices[0]], c)] for c in scene.cameras)
            time_offset += time.time() + 0.05 - first
        for f, frame, views in frame_views(scene, indices, time_offset=time_offset, with_rgb=not args.no_rgb):
            stamp = min(v.stamp_s for v in views)
            lag = 0.0
            if args.stamp_now:
                wait = stamp - time.time()
                if wait > 0:
                    time.sleep(wait)
                else:
                    # late (decoding fell behind): the set is stamped when it is sent, as a camera
                    # that could not keep its rate would stamp it, so its age stays true
                    lag = -wait
                    for v in views:
                        v.stamp_s += lag
                    stamp += lag
            message = encode_frame_set(f, views)
            if args.realtime and not args.stamp_now:
                if t0_stamp is None:
                    t0_stamp, t0_wall = stamp, time.monotonic()
                due = t0_wall + (stamp - t0_stamp)
                wait = due - time.monotonic()
                if wait > 0:
                    time.sleep(wait)
                else:
                    lag = -wait
            try:
                send(message)
            except OSError as e:
                raise SendError(f"{target}: sending frame set {f} failed ({e.strerror or e})") from None
            count += 1
            total += len(message)
            if args.verbose:
                print(f"frame set {f} (frame {frame}): {len(scene.cameras)} cameras, stamp {stamp:.6f} s, "
                      f"{len(message)} bytes" + (f", {lag * 1e3:.1f} ms late" if lag > 0.001 else ""),
                      file=log, flush=True)
    finally:
        if sock is not None:
            try:
                sock.shutdown(socket.SHUT_WR)
            except OSError:
                pass
            sock.close()
        elif args.dump != "-":
            sink.close()
        else:
            sink.flush()
    print(f"sent {count} frame sets, {total / 1e6:.2f} MB, {time.monotonic() - started:.2f} s", file=log, flush=True)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    try:
        return run(argv)
    except (SendError, ValueError) as e:
        sys.stderr.write(f"{PROG}: error: {e}\n")
        return 1
    except OSError as e:
        sys.stderr.write(f"{PROG}: error: {e}\n")
        return 1
    except KeyboardInterrupt:
        sys.stderr.write(f"{PROG}: interrupted\n")
        return 130


if __name__ == "__main__":
    sys.exit(main())
