#!/usr/bin/env python3
"""Whether two listereo model or checkpoint files hold the same tensors, byte for byte:

    scripts/compare_models.py A.pt B.pt     (exit 0: every tensor identical, 1: not)

A file is a LibTorch archive whose data/N entries are the tensors (weights, BatchNorm statistics); the
record of the run (bag paths, times) lives outside them, so two runs of one recipe in different folders
compare equal when their weights are. A checkpoint's optimizer state is an archive inside one uint8
tensor, and LibTorch writes its entries in an order that changes from run to run: its tensors are
compared as a multiset. Reads the files as zip archives only; loads nothing into LibTorch."""
import collections
import io
import sys
import zipfile


def tensors(archive):
    """{index: bytes} of the archive's data/N entries."""
    out = {}
    for name in archive.namelist():
        parts = name.split("/")
        if len(parts) >= 2 and parts[-2] == "data":
            out[parts[-1]] = archive.read(name)
    return out


def nested(blob):
    """The archive inside a tensor (a checkpoint's optimizer state), or None."""
    if not blob.startswith(b"PK\x03\x04"):
        return None
    try:
        return zipfile.ZipFile(io.BytesIO(blob))
    except zipfile.BadZipFile:
        return None


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    a, b = (tensors(zipfile.ZipFile(p)) for p in sys.argv[1:])
    if sorted(a) != sorted(b):
        print(f"different tensor sets: {len(a)} and {len(b)} tensors")
        return 1
    differing, reordered = [], []
    for key in sorted(a, key=int):
        if a[key] == b[key]:
            continue
        inner_a, inner_b = nested(a[key]), nested(b[key])
        if inner_a and inner_b and collections.Counter(tensors(inner_a).values()) == \
                collections.Counter(tensors(inner_b).values()):
            reordered.append(key)
            continue
        differing.append(key)
    if differing:
        print(f"{len(differing)} of {len(a)} tensors differ: {', '.join(differing[:20])}")
        return 1
    note = f" (tensor {', '.join(reordered)}: the optimizer state, the same tensors in another order)" if reordered else ""
    print(f"all {len(a)} tensors identical{note}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
