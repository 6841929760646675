#!/usr/bin/env python3
"""Writes the corrupted kinematic-map files of this folder from one real, small map.

    build/ctamp kinmap build --resolution 0.3 --angle-step 1.0 --pair top/Oz1 --out small.ctkm
    python3 tests/data/bad/kinmap/make_corrupt_maps.py small.ctkm tests/data/bad/kinmap

Layout: docs/formats/kinmap.md. Files named *_crc.ctkm carry a recomputed checksum, so that
the loader's checks behind the checksum (counts, values, sizes) are reached as well.
"""
import struct
import sys
import zlib


def with_crc(body: bytes) -> bytes:
    """body without its last 4 bytes, then the CRC-32 of that."""
    body = body[:-4]
    return body + struct.pack("<I", zlib.crc32(body) & 0xFFFFFFFF)


def main() -> None:
    src, out = sys.argv[1], sys.argv[2]
    data = open(src, "rb").read()
    assert data[:8] == b"CTKINMAP"
    size = len(data)

    # Offsets of the header fields after the fixed header (magic, version, file size).
    pos = 20
    name_len = struct.unpack_from("<I", data, pos)[0]
    name_at = pos + 4
    pos = name_at + name_len
    ident_len = struct.unpack_from("<I", data, pos)[0]
    ident_at = pos + 4
    pos = ident_at + ident_len
    resolution_at = pos
    angle_step_at = pos + 8
    samples_at = pos + 16
    pair_count_at = pos + 28
    pos = pair_count_at + 4
    pair_name_len = struct.unpack_from("<I", data, pos)[0]
    pos += 4 + pair_name_len + 12 * 8  # the first (and only) pair: name, R_p, axis
    grid_at = pos  # left arm: origin (3 x i32), then size (3 x i32)

    def put(name: str, content: bytes) -> None:
        with open(f"{out}/{name}", "wb") as f:
            f.write(content)

    def patched(at: int, fmt: str, value) -> bytearray:
        b = bytearray(data)
        struct.pack_into(fmt, b, at, value)
        return b

    put("empty.ctkm", b"")
    put("truncated_in_magic.ctkm", data[:5])
    put("truncated_in_size.ctkm", data[:16])
    put("truncated_in_name.ctkm", data[: name_at + 3])
    put("truncated_in_body.ctkm", data[: size // 2])
    put("truncated_last_byte.ctkm", data[:-1])
    put("extra_bytes.ctkm", data + b"\0\0\0\0")

    b = bytearray(data)
    b[name_at] ^= 0x20  # a bit of the robot name
    put("flipped_header_byte.ctkm", b)
    b = bytearray(data)
    b[size * 3 // 4] ^= 0xFF  # a byte in the right arm's map
    put("flipped_body_byte.ctkm", b)
    b = bytearray(data)
    b[-1] ^= 0x01  # the checksum itself
    put("flipped_checksum.ctkm", b)

    put("wrong_magic.ctkm", b"CTKINMAQ" + data[8:])
    put("wrong_version.ctkm", patched(8, "<I", 99))
    put("size_too_large.ctkm", patched(12, "<Q", size + 100))
    put("size_too_small.ctkm", patched(12, "<Q", size - 100))
    put("size_zero.ctkm", patched(12, "<Q", 0))
    put("size_huge.ctkm", patched(12, "<Q", 2**63))

    # Behind a valid checksum: what only a broken writer could produce.
    put("name_length_huge_crc.ctkm", with_crc(patched(20, "<I", 0xFFFFFFF0)))
    put("resolution_nan_crc.ctkm", with_crc(patched(resolution_at, "<d", float("nan"))))
    put("resolution_negative_crc.ctkm", with_crc(patched(resolution_at, "<d", -0.3)))
    put("angle_step_zero_crc.ctkm", with_crc(patched(angle_step_at, "<d", 0.0)))
    put("angle_samples_wrong_crc.ctkm", with_crc(patched(samples_at, "<I", 9)))  # 7 is right
    put("pair_count_zero_crc.ctkm", with_crc(patched(pair_count_at, "<I", 0)))
    put("pair_count_huge_crc.ctkm", with_crc(patched(pair_count_at, "<I", 100000)))
    put("grid_size_negative_crc.ctkm", with_crc(patched(grid_at + 12, "<i", -4)))
    put("grid_size_huge_crc.ctkm", with_crc(patched(grid_at + 12, "<i", 1 << 20)))
    ident = bytearray(data)
    ident[ident_at : ident_at + ident_len] = b"0" * ident_len
    put("other_robot_crc.ctkm", with_crc(ident))


if __name__ == "__main__":
    main()
