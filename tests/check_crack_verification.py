"""Check the tables of `snakemake -j2 crack_verification` against issue 24's targets (CI).

Run from the workflow's directory after the target: ``python tests/check_crack_verification.py``.
Exits non-zero, naming each miss: a K_I of our FE more than 3 % from the handbook (a/W 0.1-0.6,
bending and tension) or a deep crack's K_II sqrt(b)/Q in shear more than 3 % from its limit, a
last mesh refinement changing K by 2 % or more, a crack path whose outcome is not Lewicki &
Ballarini's (tooth or rim fracture; "either" takes both).
"""

import csv
import sys
from pathlib import Path

from gearcrack.mechanics.crack_verification import DEEP_SHEAR_CASE

TABLES = Path("results/verification")


def rows(name: str) -> list[dict[str, str]]:
    with open(TABLES / name, newline="") as handle:
        return list(csv.DictReader(handle))


def misses() -> list[str]:
    found = []
    for row in rows("sif.csv"):
        if (
            row["case"] in ("bending K_I", "tension K_I", DEEP_SHEAR_CASE)
            and abs(float(row["relative_error"])) >= 0.03
        ):
            found.append(
                f"sif.csv: {row['case']} at a/W {row['a_over_w']}: {row['relative_error']}"
            )
    last = {}
    for row in rows("sif_convergence.csv"):
        last[row["case"], row["a_over_w"]] = row["change_from_coarser"]
    for (case, ratio), change in last.items():
        if abs(float(change)) >= 0.02:
            found.append(f"sif_convergence.csv: {case} a/W {ratio}: last refinement {change}")
    outcomes = {r["case"]: (r["outcome"], r["expected"]) for r in rows("crack_path.csv")}
    for case, (outcome, expected) in outcomes.items():
        if expected not in ("either", "configured") and outcome != expected:
            found.append(f"crack_path.csv: {case}: {outcome} fracture, expected {expected}")
    return found


if __name__ == "__main__":
    problems = misses()
    for problem in problems:
        print(problem, file=sys.stderr)
    print(f"crack verification: {len(problems)} target(s) missed")
    sys.exit(1 if problems else 0)
