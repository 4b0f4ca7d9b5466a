"""The paper's tables of data/paper/ for the examples' scripts."""
import csv
import os

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "paper")


def read_table7():
    """Table 7 (the LDEM granite series): {b in mm: {column: value as text}}."""
    with open(os.path.join(DATA, "table7_ldem_granite.csv")) as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        return {int(r["b_mm"]): r for r in rows}
