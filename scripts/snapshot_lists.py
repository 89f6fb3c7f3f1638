#!/usr/bin/env python3
"""snapshot_lists.py CASE RUN_JSON [CASE RUN_JSON ...]: the analysed snapshots of each packing.

Prints one word per case, CASE=1,2,...: every snapshot after the settled one (0), counted in the
packer's own run record X.run.json (written with X.h5). pipeline/pipeline.mk reads it as it
parses the second step of a paper goal, so the snapshot list needs no included makefile (GNU
make remakes those even under -n). An unreadable record is named, with exit 2.
"""
import json
import sys


def main(argv):
    if len(argv) % 2:
        print("snapshot_lists.py: arguments are CASE RUN_JSON pairs", file=sys.stderr)
        return 2
    words = []
    for case, path in zip(argv[::2], argv[1::2]):
        try:
            with open(path) as f:
                count = len(json.load(f)["snapshots"])
        except (OSError, ValueError, KeyError, TypeError) as e:
            print(f"{path}: cannot count the snapshots ({type(e).__name__}: {e}) "
                  f"(fix: rerun the packer for case {case})", file=sys.stderr)
            return 2
        words.append(case + "=" + ",".join(str(k) for k in range(1, count)))
    print(" ".join(words))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
