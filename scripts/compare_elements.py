#!/usr/bin/env python3
"""Compares two element tables written by radiosity-bake --out-elements on the same mesh (the
same elements, in any order: they are matched by centroid and normal), and prints the relative
L2 difference of B (area-weighted), of the reflected radiosity B - E, and the worst element.

    scripts/compare_elements.py test.csv reference.csv
"""
import csv
import math
import sys


def load(path):
    table = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            key = tuple(round(float(row[k]), 9) for k in ("cx", "cy", "cz", "nx", "ny", "nz"))
            table[key] = row
    return table


def main(test_path, reference_path):
    test, reference = load(test_path), load(reference_path)
    if test.keys() != reference.keys():
        sys.exit(f"{test_path} and {reference_path} are not the same mesh")
    squared = reference_squared = reflected = reflected_reference = 0.0
    worst = 0.0
    for key, ref in reference.items():
        row = test[key]
        area = float(ref["area"])
        for c in "rgb":
            b, b_ref = float(row["b_" + c]), float(ref["b_" + c])
            e = float(ref["emit_" + c])
            squared += area * (b - b_ref) ** 2
            reference_squared += area * b_ref ** 2
            reflected += area * ((b - e) - (b_ref - e)) ** 2
            reflected_reference += area * (b_ref - e) ** 2
            if b_ref - e > 1e-3 * max(1e-30, b_ref):
                worst = max(worst, abs(b - b_ref) / b_ref)
    print(f"elements {len(reference)}  L2(B) {math.sqrt(squared / reference_squared):.3e}  "
          f"L2(B - E) {math.sqrt(reflected / reflected_reference):.3e}  worst {worst:.3e}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
