#!/usr/bin/env python3
"""Writes the seed corpus of fuzz_mcap (test/fuzz/corpus/mcap/): small valid MCAP files, one per
chunk compression (none, zstd, lz4), each with a 16UC1 depth Image and a compressedDepth
CompressedImage. Chunks are compressed by the zstd and lz4 command-line tools (Debian's zstd and
lz4 packages), so the seeds do not depend on the reader under test.
Usage: test/fuzz/make_mcap_seeds.py [OUT_DIR]"""
import pathlib
import struct
import subprocess
import sys
import zlib

MAGIC = b"\x89MCAP0\r\n"


def s(text):
    b = text.encode()
    return struct.pack("<I", len(b)) + b


def record(op, body):
    return struct.pack("<BQ", op, len(body)) + body


class Cdr:
    """ROS 2 CDR (little endian), aligned from after the 4-byte encapsulation header."""

    def __init__(self):
        self.b = bytearray()

    def align(self, n):
        while len(self.b) % n:
            self.b.append(0)

    def u32(self, v):
        self.align(4)
        self.b += struct.pack("<I", v)

    def i32(self, v):
        self.align(4)
        self.b += struct.pack("<i", v)

    def u8(self, v):
        self.b.append(v)

    def string(self, text):
        self.u32(len(text) + 1)
        self.b += text.encode() + b"\0"

    def octets(self, data):
        self.u32(len(data))
        self.b += data

    def bytes(self):
        return b"\x00\x01\x00\x00" + bytes(self.b)


def header(c, sec):
    c.i32(sec)
    c.u32(0)
    c.string("tof")


def image(width, height):
    c = Cdr()
    header(c, 1)
    c.u32(height)
    c.u32(width)
    c.string("16UC1")
    c.u8(0)
    c.u32(2 * width)
    c.octets(b"".join(struct.pack("<H", 1000 + i) for i in range(width * height)))
    return c.bytes()


def png16(width, height):
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))
    rows = b"".join(b"\0" + b"".join(struct.pack(">H", 1200) for _ in range(width)) for _ in range(height))
    ihdr = struct.pack(">IIBBBBB", width, height, 16, 0, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(rows)) + chunk(b"IEND", b"")


def compressed_depth(width, height):
    c = Cdr()
    header(c, 2)
    c.string("16UC1; compressedDepth png")
    c.octets(b"\0" * 12 + png16(width, height))
    return c.bytes()


def compress(codec, data):
    if codec == "":
        return data
    tool = ["zstd", "-q", "-c"] if codec == "zstd" else ["lz4", "-q", "-c"]
    return subprocess.run(tool, input=data, stdout=subprocess.PIPE, check=True).stdout


def mcap(codec):
    out = bytearray(MAGIC)
    out += record(0x01, s("ros2") + s("glassfuse-seed"))
    schemas = [(1, "sensor_msgs/msg/Image"), (2, "sensor_msgs/msg/CompressedImage")]
    for sid, name in schemas:
        out += record(0x03, struct.pack("<H", sid) + s(name) + s("ros2msg") + s(""))
    for cid, (sid, _) in enumerate(schemas):
        out += record(0x04, struct.pack("<HH", cid, sid) + s(["/depth", "/depth/compressedDepth"][cid]) + s("cdr") + struct.pack("<I", 0))
    records = bytearray()
    for cid, payload in enumerate([image(4, 3), compressed_depth(4, 3)]):
        records += record(0x05, struct.pack("<HIQQ", cid, 0, 10 + cid, 10 + cid) + payload)
    data = compress(codec, bytes(records))
    body = struct.pack("<QQQI", 10, 11, len(records), zlib.crc32(records)) + s(codec) + struct.pack("<Q", len(data)) + data
    out += record(0x06, body)
    out += record(0x0F, struct.pack("<I", 0))
    out += record(0x02, struct.pack("<QQI", 0, 0, 0))
    out += MAGIC
    return bytes(out)


def main():
    out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).parent / "corpus" / "mcap")
    out.mkdir(parents=True, exist_ok=True)
    for codec in ["", "zstd", "lz4"]:
        (out / f"depth_{codec or 'none'}.mcap").write_bytes(mcap(codec))
    print(f"wrote 3 seeds to {out}")


if __name__ == "__main__":
    main()
