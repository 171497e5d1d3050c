#!/usr/bin/env python3
"""How a trackdyn recording's channels compress, and whether two recordings
hold the same messages (docs/performance.md, "The sleepers' chunks apart:
measured, not kept").

Usage:
  recording_channels.py channels REC.mcap...     each topic kind's share of the
      message bytes and its zstd ratio (level -1, the topic's records alone,
      in pieces of 4 MiB), and the file's own chunks' ratio
  recording_channels.py trials CHUNK TRIAL REC.mcap...
      /track/sleepers' records cut into chunks of CHUNK bytes: for each, the
      zstd ratio of its first TRIAL bytes / of the whole chunk
  recording_channels.py same A.mcap B.mcap
      every message (topic, sequence, log and publish time, bytes), read in
      log-time order through the indexes, the metadata but for the commit
      and the attachments are the same; exit 1 if not
Needs: pip install mcap zstandard   (a venv is fine)
"""
import collections
import os
import re
import struct
import sys

import zstandard
from mcap.reader import make_reader

ZSTD = zstandard.ZstdCompressor(level=-1)


def record(channel_id, m):
    """The message's record as a chunk holds it."""
    return struct.pack("<BQHIQQ", 5, 22 + len(m.data), channel_id, m.sequence,
                       m.log_time, m.publish_time) + m.data


def channels(paths):
    for path in paths:
        with open(path, "rb") as f:
            r = make_reader(f)
            chunk_indexes = r.get_summary().chunk_indexes
            kinds = collections.defaultdict(lambda: [bytearray(), 0, 0, 0])
            for _, ch, m in r.iter_messages(log_time_order=False):
                k = kinds[re.sub(r"\d+", "N", ch.topic)]
                k[0] += record(ch.id, m)
                k[3] += 1
                if len(k[0]) > 4 << 20:
                    k[1] += len(k[0])
                    k[2] += len(ZSTD.compress(bytes(k[0])))
                    k[0] = bytearray()
        for k in kinds.values():
            if k[0]:
                k[1] += len(k[0])
                k[2] += len(ZSTD.compress(bytes(k[0])))
        total = sum(k[1] for k in kinds.values())
        u = sum(c.uncompressed_size for c in chunk_indexes)
        c = sum(c.compressed_size for c in chunk_indexes)
        print(f"{os.path.basename(path)}: {os.path.getsize(path)} bytes, {len(chunk_indexes)} chunks, "
              f"their records {u} -> {c} ({c / u:.3f})")
        for name, (_, b, z, n) in sorted(kinds.items(), key=lambda kv: -kv[1][1]):
            print(f"  {name:32s} {n:8d} messages {b:11d} bytes {100 * b / total:5.1f} %  ratio {z / b:.3f}")


def trials(chunk, trial, paths):
    for path in paths:
        rows, buf = [], bytearray()

        def cut():
            head = bytes(buf[:trial])
            rows.append((len(ZSTD.compress(head)) / len(head), len(ZSTD.compress(bytes(buf))) / len(buf)))

        with open(path, "rb") as f:
            for _, ch, m in make_reader(f).iter_messages(topics=["/track/sleepers"], log_time_order=False):
                if len(buf) > chunk:
                    cut()
                    buf = bytearray()
                buf += record(ch.id, m)
        if buf:
            cut()
        print(os.path.basename(path), " ".join(f"{a:.3f}/{b:.3f}" for a, b in rows))


def same(a_path, b_path):
    def load(path):
        with open(path, "rb") as f:
            r = make_reader(f)
            msgs = [(m.log_time, ch.topic, m.sequence, m.publish_time, bytes(m.data))
                    for _, ch, m in r.iter_messages(log_time_order=True)]
            if [m[0] for m in msgs] != sorted(m[0] for m in msgs):
                sys.exit(f"{path}: messages not in log-time order")
            meta = [(m.name, {k: v for k, v in m.metadata.items() if k != "git_commit"})
                    for m in r.iter_metadata()]
            att = [(a.name, bytes(a.data)) for a in r.iter_attachments()]
        # Messages of one time on several topics: the chunks' order may differ.
        msgs.sort(key=lambda m: (m[0], m[1], m[2]))
        return msgs, meta, att

    a, b = load(a_path), load(b_path)
    problems = []
    if a[0] != b[0]:
        diff = next((i for i, (x, y) in enumerate(zip(a[0], b[0])) if x != y), min(len(a[0]), len(b[0])))
        problems.append(f"messages differ ({len(a[0])} / {len(b[0])}), first at {diff}")
    if a[1] != b[1]:
        problems.append("metadata differ")
    if a[2] != b[2]:
        problems.append("attachments differ")
    for p in problems:
        print(p)
    if problems:
        sys.exit(1)
    print(f"same: {len(a[0])} messages, {len(a[1])} metadata records, {len(a[2])} attachments")


if __name__ == "__main__":
    args = sys.argv[1:]
    if len(args) >= 2 and args[0] == "channels":
        channels(args[1:])
    elif len(args) >= 4 and args[0] == "trials":
        trials(int(args[1]), int(args[2]), args[3:])
    elif len(args) == 3 and args[0] == "same":
        same(args[1], args[2])
    else:
        sys.exit(__doc__)
