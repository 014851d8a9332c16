"""Checks a gzip-compressed EuRoC folder against the same run written plainly, with readers
somebody else wrote: every .csv of PLAIN has a .csv.gz in GZIP (and nothing else differs in
name), Python's gzip inflates it to the same bytes, and pandas.read_csv and numpy.loadtxt open
the .csv.gz directly and give exactly the values they give for the .csv.

usage: check_gzip_csv.py PLAIN_DIR GZIP_DIR
"""
import gzip
import os
import sys

import numpy
import pandas


def csv_files(root, suffix):
    out = set()
    for folder, _, names in os.walk(root):
        for name in names:
            if name.endswith(suffix):
                out.add(os.path.relpath(os.path.join(folder, name), root)[: -len(suffix)])
    return out


def main(plain_dir, gzip_dir):
    plain = csv_files(plain_dir, ".csv")
    packed = csv_files(gzip_dir, ".csv.gz")
    assert plain, "no .csv in " + plain_dir
    assert plain == packed, "file sets differ: %s" % sorted(plain ^ packed)
    assert not csv_files(gzip_dir, ".csv"), "plain .csv left in the gzip folder"
    checked_values = 0
    for name in sorted(plain):
        a = os.path.join(plain_dir, name + ".csv")
        b = os.path.join(gzip_dir, name + ".csv.gz")
        with open(a, "rb") as f, gzip.open(b, "rb") as g:
            assert f.read() == g.read(), name + ": inflated bytes differ"
        frame_a = pandas.read_csv(a)
        frame_b = pandas.read_csv(b)  # compression inferred from the name
        assert list(frame_a.columns) == list(frame_b.columns), name
        assert frame_a.equals(frame_b), name + ": pandas values differ"
        if len(frame_a) > 0 and all(k.kind in "if" for k in frame_a.dtypes):
            array_a = numpy.loadtxt(a, delimiter=",", ndmin=2)
            array_b = numpy.loadtxt(b, delimiter=",", ndmin=2)
            assert array_a.shape == array_b.shape, name
            assert numpy.array_equal(array_a, array_b), name + ": numpy values differ"
            checked_values += array_a.size
        print("%s: %d rows equal" % (name, len(frame_a)))
    assert checked_values > 0
    print("OK %d files, %d numeric values equal" % (len(plain), checked_values))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
