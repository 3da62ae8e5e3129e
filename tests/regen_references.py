"""Regenerate ``tests/reference/`` from the default study on purpose (``make references``).

Use it after a change that is meant to alter the results (a model fix, a new figure style):
it reruns the study with ``snakemake -j2`` and copies its figures and data extract into
tests/reference/, which you then review and commit.
"""

import shutil
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from regression import REFERENCE, STUDY, extract  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    snakemake = Path(sys.executable).parent / "snakemake"
    subprocess.run([str(snakemake), "-j2"], cwd=ROOT, check=True)
    REFERENCE.mkdir(exist_ok=True)
    for old in REFERENCE.glob("fig_*.png"):
        old.unlink()
    for figure in sorted((ROOT / "results" / STUDY / "figures").glob("fig_*.png")):
        shutil.copyfile(figure, REFERENCE / figure.name)
    data = extract(ROOT / "results", STUDY)
    data.attrs = {"title": f"reference extract of study {STUDY}"}
    data.to_netcdf(REFERENCE / f"{STUDY}_extract.nc", engine="netcdf4")
    print(
        f"wrote {len(list(REFERENCE.glob('fig_*.png')))} figures and the data extract to "
        f"{REFERENCE}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
