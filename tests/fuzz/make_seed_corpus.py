#!/usr/bin/env python3
"""Writes the hand-made seed inputs of tests/fuzz/corpus/ (committed; rerun
only to change them). The real fixtures (tests/data) are passed to the
fuzzers as extra corpus directories by CMakeLists.txt, not copied here.

  tests/fuzz/make_seed_corpus.py [--cache_from=build/ssli]

Each seed is one bad-input kind seen in hostile testing (README
"Reliability"): huge finite coordinates, control bytes, a very long header,
CRLF and a byte-order mark, duplicate rows, truncations, wrong mode counts.
With --cache_from, the dataset-cache seeds are made by that ssli binary
from tests/data/argoverse_sample/data/3861.csv.
"""
import argparse
import os
import struct
import subprocess
import sys
import tempfile
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
CORPUS = os.path.join(HERE, "corpus")
SAMPLE = os.path.join(ROOT, "tests", "data", "argoverse_sample", "data", "3861.csv")


def write(target, name, data):
    d = os.path.join(CORPUS, target)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def csv_seeds():
    lines = open(SAMPLE).read().splitlines()
    def with_field(line, column, value):
        out = list(lines)
        fields = out[line - 1].split(",")
        fields[column] = value
        out[line - 1] = ",".join(fields)
        return "\n".join(out) + "\n"
    # 3861.csv: line 5 is the first AGENT row, columns 3 and 4 are X and Y.
    write("csv_scene_fuzzer", "huge_x_1e39.csv", with_field(5, 3, "1e39"))
    write("csv_scene_fuzzer", "huge_y_1e300.csv", with_field(5, 4, "-1e300"))
    write("csv_scene_fuzzer", "nan_x.csv", with_field(5, 3, "nan"))
    write("csv_scene_fuzzer", "esc_object_type.csv", with_field(5, 2, "CAR\x1b[2J"))
    write("csv_scene_fuzzer", "crlf_bom.csv", "\ufeff" + "\r\n".join(lines) + "\r\n")
    write("csv_scene_fuzzer", "long_header.csv", "H" * 100000 + "\n" + "\n".join(lines[1:]))
    write("csv_scene_fuzzer", "duplicate_row.csv", "\n".join(lines + [lines[5]]) + "\n")
    write("csv_scene_fuzzer", "truncated.csv", "\n".join(lines)[: len("\n".join(lines)) // 2])
    write("csv_scene_fuzzer", "header_only.csv", lines[0] + "\n")
    write("csv_scene_fuzzer", "binary.csv", bytes(range(256)))


def map_seeds():
    node = '  <node id="{}" x="{}" y="{}" />\n'
    way = ('  <way lane_id="{}">\n'
           '    <tag k="has_traffic_control" v="False" />\n'
           '    <tag k="turn_direction" v="NONE" />\n'
           '    <tag k="is_intersection" v="False" />\n'
           '    <tag k="l_neighbor_id" v="None" />\n'
           '    <tag k="r_neighbor_id" v="None" />\n'
           '{}'
           '    <nd ref="1" />\n    <nd ref="2" />\n'
           '  </way>\n')
    def vector_map(nodes, ways, city=' city="FUZZ"'):
        return '<?xml version="1.0"?>\n<ArgoverseVectorMap{}>\n{}{}</ArgoverseVectorMap>\n'.format(
            city, "".join(nodes), "".join(ways))
    good = [node.format(1, 0, 0), node.format(2, 10, 0)]
    write("map_xml_fuzzer", "two_lanes.xml",
          vector_map(good, [way.format(7, '    <tag k="successor" v="8" />\n'), way.format(8, "")]))
    write("map_xml_fuzzer", "huge_node.xml",
          vector_map([node.format(1, "1e300", 0), node.format(2, 10, 0)], [way.format(7, "")]))
    write("map_xml_fuzzer", "dangling_successor.xml",
          vector_map(good, [way.format(7, '    <tag k="successor" v="99" />\n')]))
    write("map_xml_fuzzer", "misspelt_tag.xml",
          vector_map(good, [way.format(7, '    <tag k="sucessor" v="7" />\n')]))
    write("map_xml_fuzzer", "unclosed.xml", vector_map(good, [way.format(7, "")])[:-30])
    write("map_xml_fuzzer", "esc_element.xml", vector_map(good + ["  <x\x1b[2J />\n"], []))


def prediction_rows(modes, probabilities, scene="3861", track="t1"):
    rows = ["scene,track,mode,prob,step,x,y"]
    for m in range(modes):
        for step in range(1, 31):
            rows.append("{},{},{},{},{},{},{}".format(scene, track, m, probabilities[m], step,
                                                     1.5 * step + m, -0.25 * step))
    return "\n".join(rows) + "\n"


def prediction_seeds():
    write("predictions_fuzzer", "six_modes.csv", prediction_rows(6, [0.5, 0.1, 0.1, 0.1, 0.1, 0.1]))
    write("predictions_fuzzer", "five_modes_sum_short.csv",
          prediction_rows(5, [0.5, 0.1, 0.1, 0.1, 0.1]))
    write("predictions_fuzzer", "one_mode.csv", prediction_rows(1, [1.0]))
    text = prediction_rows(2, [0.5, 0.5]).replace(",1.5,", ",1e300,", 1)
    write("predictions_fuzzer", "huge_x.csv", text)
    write("predictions_fuzzer", "comma_scene.csv", prediction_rows(1, [1.0], scene="a\x1bb"))


def checkpoint_bytes(payload, magic=b"SSLICKPT", version=1):
    return magic + struct.pack("<IQI", version, len(payload), zlib.crc32(payload)) + payload


def checkpoint_payload(n_params=4, initialized=True, moments=None):
    def string(s):
        return struct.pack("<Q", len(s)) + s
    def floats(values):
        return struct.pack("<Q", len(values)) + struct.pack("<%df" % len(values), *values)
    p = string(b"toy:4") + string(b'{"seed":1}') + struct.pack("<d", 0.5)
    params = [0.25 * i for i in range(n_params)]
    m = params if moments is None else moments
    p += floats(params) + floats(m) + floats(m)
    p += struct.pack("<B", 1 if initialized else 0)
    p += struct.pack("<qqiq", 3, 3, 0, 3)  # iteration, adam_step, epoch, batch_in_epoch
    p += struct.pack("<Q", 4) + struct.pack("<4q", 3, 1, 0, 2)  # order
    p += struct.pack("<4Q", 1, 2, 3, 4)  # rng
    p += struct.pack("<iqdq", 0, 0, 1.25, 3)
    return p


def checkpoint_seeds():
    good = checkpoint_payload()
    # First byte: 1 = the bytes are the whole file, 0 = a payload to wrap.
    write("checkpoint_reader_fuzzer", "whole_file.bin", b"\x01" + checkpoint_bytes(good))
    write("checkpoint_reader_fuzzer", "payload.bin", b"\x00" + good)
    write("checkpoint_reader_fuzzer", "moment_count_mismatch.bin",
          b"\x00" + checkpoint_payload(moments=[0.0]))
    write("checkpoint_reader_fuzzer", "truncated_file.bin", b"\x01" + checkpoint_bytes(good)[:40])
    write("checkpoint_reader_fuzzer", "bad_version.bin", b"\x01" + checkpoint_bytes(good, version=7))
    flipped = bytearray(checkpoint_bytes(good))
    flipped[40] ^= 0x10
    write("checkpoint_reader_fuzzer", "flipped_byte.bin", b"\x01" + bytes(flipped))


def cache_seeds(ssli):
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "data")
        os.makedirs(data)
        with open(SAMPLE, "rb") as src, open(os.path.join(data, "3861.csv"), "wb") as dst:
            dst.write(src.read())
        out = os.path.join(tmp, "x.cache")
        subprocess.run([ssli, "cache", "--data=" + data, "--out=" + out, "--threads=1"], check=True,
                       stdout=subprocess.DEVNULL)
        cache = open(out, "rb").read()
    # First byte: 1 = a whole cache file, 0 = one record's payload.
    write("cache_reader_fuzzer", "one_scene.bin", b"\x01" + cache)
    write("cache_reader_fuzzer", "truncated.bin", b"\x01" + cache[: len(cache) // 2])
    meta_size = struct.unpack_from("<Q", cache, 12)[0]
    record = 24 + meta_size
    size = struct.unpack_from("<Q", cache, record + 8)[0]
    write("cache_reader_fuzzer", "record_payload.bin", b"\x00" + cache[record + 16: record + 16 + size])
    flipped = bytearray(cache)
    flipped[21] ^= 0x01  # in the metadata JSON
    write("cache_reader_fuzzer", "flipped_metadata.bin", b"\x01" + bytes(flipped))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--cache_from", help="ssli binary that makes the cache seeds")
    args = parser.parse_args()
    csv_seeds()
    map_seeds()
    prediction_seeds()
    checkpoint_seeds()
    if args.cache_from:
        cache_seeds(args.cache_from)
    return 0


if __name__ == "__main__":
    sys.exit(main())
