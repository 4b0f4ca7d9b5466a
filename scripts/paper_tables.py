"""The paper's tables of data/paper/ for the examples' scripts."""
import csv
import os

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "data", "paper")


def read_table7():
    """Table 7 (the LDEM granite series): {b in mm: {column: value as text}}."""
    with open(os.path.join(DATA, "table7_ldem_granite.csv")) as f:
        rows = csv.DictReader(line for line in f if not line.startswith("#"))
        return {int(r["b_mm"]): r for r in rows}


def experimental_s():
    """The s the paper prints for its experiments (Tables 1, 2 and 4):
    {"Table 1 (Carpinteri and Ferro)": [s, ...], "Table 2 (van Vliet)": [...],
    "Table 4 (polystyrene)": [...]}."""
    tables = (("Table 1 (Carpinteri and Ferro)", "table1_carpinteri_ferro.csv"),
              ("Table 2 (van Vliet)", "table2_van_vliet.csv"),
              ("Table 4 (polystyrene)", "table4_polystyrene.csv"))
    result = {}
    for label, name in tables:
        with open(os.path.join(DATA, name)) as f:
            rows = csv.DictReader(line for line in f if not line.startswith("#"))
            result[label] = [float(r["s_printed"]) for r in rows if r["s_printed"]]
    return result
