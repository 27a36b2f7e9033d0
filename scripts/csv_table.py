"""The CSV series rbcsph writes (series.csv, cell.csv, suspension.csv, ...) as columns, for the
plot scripts beside this file: {name: numpy array}, the header's units ("t [s]") dropped from
the names; a file with a header only gives empty columns."""
import csv

import numpy as np


def read_csv(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    names = [h.split(" [")[0] for h in rows[0]]
    data = np.array([[float(v) for v in r] for r in rows[1:]]) if len(rows) > 1 else np.zeros((0, len(names)))
    return {n: data[:, i] for i, n in enumerate(names)}
