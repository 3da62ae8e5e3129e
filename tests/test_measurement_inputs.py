"""Bad measurement inputs: each refused naming the key and the file.

Before any job where the settings and the files' headers tell, else by the job that reads the
samples.
Every case edits one good measurement (records in a temporary data folder) and must raise,
naming the key (``config: measurement_settings.m.KEY``) and, for a file, the file.  Two cases
run through the command line, as tests/test_bad_inputs.py does: ``snakemake`` exits non-zero
without a Python traceback, before any job (parse time) or from the job (the samples).
"""

import copy
import gzip
import types

import numpy as np
import pytest
import scipy.io.wavfile
import yaml

from gearcrack.study import measurement_settings as mset
from gearcrack.study import measurements as mm
from gearcrack.study.config import ConfigError
from gearcrack.study.settings import schema_errors

from .conftest import ROOT
from .regression import copy_working_tree, run_snakemake

S = 300  # samples per revolution of the good records (10 revolutions each)


def _study(friction: bool) -> types.SimpleNamespace:
    """What the measurement checks read of a study: its pinion's teeth, whether it has friction."""
    dynamics = types.SimpleNamespace(friction=types.SimpleNamespace(active=friction))
    return types.SimpleNamespace(
        pair=types.SimpleNamespace(n_pinion=19), settings=types.SimpleNamespace(dynamics=dynamics)
    )


STUDIES = {"thesis": _study(False), "thesis_friction": _study(True)}


def _signal(n=3000, seed=0):
    k = np.arange(n)
    rng = np.random.default_rng(seed)
    return np.cos(2 * np.pi * 19 * k / S) + 0.1 * rng.standard_normal(n)


def _csv(path, columns: dict, *, compress=False):
    text = ",".join(columns) + "\n"
    text += "".join(
        ",".join(repr(float(v)) for v in row) + "\n" for row in zip(*columns.values(), strict=True)
    )
    path.write_bytes(gzip.compress(text.encode()) if compress else text.encode())


@pytest.fixture
def good(tmp_path):
    """A data folder with three records (two healthy) and their measurement settings."""
    for i in range(3):
        k = np.arange(3000)
        tacho = np.sin(2 * np.pi * k / S)
        _csv(tmp_path / f"r{i}.csv", {"a1": _signal(seed=i), "tacho": tacho})
    records = [
        {"id": "h0", "file": "r0.csv", "column": "a1", "condition": "healthy"},
        {"id": "h1", "file": "r1.csv", "column": "a1", "condition": "healthy"},
        {"id": "u0", "file": "r2.csv", "column": "a1", "condition": "unknown"},
    ]
    settings = {
        "data_dir": str(tmp_path),
        "records": records,
        "sample_rate_hz": 9000.0,
        "shaft_speed_hz": 30.0,
        "monitored_teeth": 19,
        "units": "m s-2",
    }
    return tmp_path, settings


def load(settings, root, studies=STUDIES):
    config = {"studies": ["x"], "study_settings": {}, "measurements": ["m"]}
    config["measurement_settings"] = {"m": copy.deepcopy(settings)}
    problems = [p for p in schema_errors(config, "config", "config") if "measurement" in p]
    if problems:
        raise ConfigError("\n".join(problems))
    return mset.load_measurements(config, root, studies)["m"]


def run_job(loaded):
    key = "config: measurement_settings.m."
    read = [mm.read_record(loaded.settings, i, f, key=key) for i, f in enumerate(loaded.files)]
    return mm.analyse(read, loaded.settings)


def test_the_good_measurement_passes(good):
    root, settings = good
    result = run_job(load(settings, root))
    assert result.values.shape == (3, 3, 16)
    tacho = {**settings, "tacho": {"column": "tacho", "pulses_per_revolution": 1}}
    del tacho["shaft_speed_hz"]
    # Pulses at samples 300, 600, ..., 2700: 8 whole revolutions between the first and last.
    assert run_job(load(tacho, root)).domains[0].count == 8


def edit(path, value):
    def apply(settings, root):
        node = settings
        *parents, last = path
        for key in parents:
            node = node[key]
        node[last] = value

    return apply


def write(name, make, column=None):
    """Record 0 read from ``name``, made by ``make(path)`` (and its column, for NumPy/WAV)."""

    def apply(settings, root):
        make(root / name)
        settings["records"][0]["file"] = name
        if column is not None:
            settings["records"][0]["column"] = column

    return apply


def _short_npy(path):
    np.save(path, _signal(500))


def _wav(path):
    scipy.io.wavfile.write(path, 8000, _signal().astype(np.float32))


def _truncated_npy(path):
    np.save(path, _signal())
    path.write_bytes(path.read_bytes()[:-100])


W = "config: measurement_settings.m"


def _teeth(settings, root):
    settings["monitored_teeth"] = 20
    settings["estimate"] = {"study": "thesis", "signal_variable": "y1"}


def _one_healthy_segment(settings, root):
    write("h.npy", lambda p: np.save(p, _signal()), column="0")(settings, root)
    for record in settings["records"]:
        record["sensor"] = "s"
    settings["records"][1]["condition"] = "unknown"


def _no_healthy(settings, root):
    for record in settings["records"]:
        record["condition"] = "unknown"


# Refused before any job: (id, edit, parts of the message)
PARSE_CASES = [
    ("unknown_column", edit(("records", 0, "column"), "a9"),
     (f"{W}.records[0].column: 'a9' is not a column of ", "r0.csv (it has a1, tacho)")),
    ("empty_file", write("empty.csv", lambda p: p.write_text("")),
     (f"{W}.records[0].file: ", "empty.csv: empty file")),
    ("truncated_npy", write("cut.npy", _truncated_npy),
     (f"{W}.records[0].file: ", "cut.npy: truncated")),
    ("short_record", write("short.npy", _short_npy, column="0"),
     (f"{W}.records[0]: short.npy holds 500 samples, 1.67 revolutions", "needs at least 3")),
    ("wav_rate", write("r.wav", _wav, column="0"),
     (f"{W}.records[0].file: ", "r.wav is sampled at 8000 Hz (its WAV header), but "
      "sample_rate_hz is 9000")),
    ("nyquist", edit(("sample_rate_hz",), 1000.0),
     (f"{W}.sample_rate_hz: records[0] has 33.3333 samples per revolution",
      "below the second mesh harmonic (order 38)")),
    ("no_healthy_for_a_sensor", edit(("records", 2, "sensor"), "other"),
     (f"{W}.records[2]: no healthy record of its sensor 'other'",)),
    ("no_healthy_at_all", _no_healthy, (f"{W}.records: no record has condition healthy",)),
    ("estimate_undefined", edit(("estimate",), {"study": "nope", "signal_variable": "y1"}),
     (f"{W}.estimate.study: 'nope' is not defined in study_settings",)),
    ("estimate_friction_signal_of_a_frictionless_study",
     edit(("estimate",), {"study": "thesis", "signal_variable": "x1_acceleration"}),
     (f"{W}.estimate.signal_variable: 'x1_acceleration' is not a signal that study 'thesis' "
      "simulates",)),
    ("estimate_friction_force_is_not_an_acceleration",
     edit(("estimate",), {"study": "thesis_friction", "signal_variable": "friction_force"}),
     (f"{W}.estimate.signal_variable: friction_force is in N, the records in m s-2",)),
    ("estimate_teeth", _teeth,
     (f"{W}.estimate.study: 'thesis''s cracked pinion has 19 teeth, but monitored_teeth is 20",)),
    ("no_rate", edit(("sample_rate_hz",), None), (f"{W}.sample_rate_hz: give the rate and speed",)),
    ("one_healthy_segment", _one_healthy_segment,
     (f"{W}.analysis.segment_revolutions: the healthy records of sensor 's' give 1 segment",)),
]  # fmt: skip


@pytest.mark.parametrize(
    ("change", "parts"), [c[1:] for c in PARSE_CASES], ids=[c[0] for c in PARSE_CASES]
)
def test_refused_before_any_job(good, change, parts):
    root, settings = good
    change(settings, root)
    with pytest.raises(ConfigError) as err:
        load(settings, root)
    for part in parts:
        assert part in str(err.value), str(err.value)


def _nan_csv(path):
    x = _signal()
    x[17] = np.nan
    _csv(path, {"a1": x, "tacho": np.sin(2 * np.pi * np.arange(3000) / S)})


def _cut_gz(path):
    _csv(path, {"a1": _signal(), "tacho": np.zeros(3000)}, compress=True)
    path.write_bytes(path.read_bytes()[:-50])


def _two_pulses(path):
    k = np.arange(3000)
    _csv(path, {"a1": _signal(), "tacho": np.where((k > 500) & (k % 1000 < 50), 1.0, 0.0)})


def _short_csv(path):
    _csv(path, {"a1": _signal(700), "tacho": np.zeros(700)})


def _tacho(settings, root):
    settings["tacho"] = {"column": "tacho", "pulses_per_revolution": 1}
    settings["shaft_speed_hz"] = None


# Refused by the job that reads the samples (CSV headers do not tell): (id, edit, message parts)
JOB_CASES = [
    ("nan_samples", write("nan.csv", _nan_csv),
     (f"{W}.records[0].file: ", "column 'a1': sample 17 is NaN")),
    ("truncated_gz", write("cut.csv.gz", _cut_gz),
     (f"{W}.records[0].file: ", "cut.csv.gz: truncated or corrupt")),
    ("header_only", write("header.csv", lambda p: p.write_text("a1,tacho\n")),
     (f"{W}.records[0].file: ", "header.csv: column 'a1' holds no samples")),
    ("short_csv", write("short.csv", _short_csv),
     (f"{W}.records[0] (", "short.csv): holds 2 whole revolutions", "needs at least 3")),
    ("two_pulses", lambda s, r: (_tacho(s, r), write("two.csv", _two_pulses)(s, r)),
     (f"{W}.records[0].tacho.column: ", "column 'tacho' holds 2 tachometer pulses; at least 3")),
]  # fmt: skip


@pytest.mark.parametrize(
    ("change", "parts"), [c[1:] for c in JOB_CASES], ids=[c[0] for c in JOB_CASES]
)
def test_refused_by_the_job(good, change, parts):
    root, settings = good
    change(settings, root)
    loaded = load(settings, root)  # the headers pass
    with pytest.raises(mm.MeasurementError) as err:
        run_job(loaded)
    message = str(err.value)
    message = message if message.startswith("config") else f"{W}.{message}"
    for part in parts:
        assert part in message, message


# --- through the command line ------------------------------------------------------------
@pytest.fixture(scope="module")
def tree(tmp_path_factory):
    root = tmp_path_factory.mktemp("measurement_inputs")
    copy_working_tree(ROOT, root, skip=("tests/", "results/"))
    data = root / "data"
    data.mkdir()
    for i in range(3):
        _csv(data / f"r{i}.csv", {"a1": _signal(seed=i), "tacho": np.zeros(3000)})
    _nan_csv(data / "nan.csv")
    return root


def _cli(root, records, *targets):
    cfg = yaml.safe_load((root / "config/config.yaml").read_text())
    cfg["studies"] = ["example_metric"]
    cfg["measurements"] = ["m"]
    cfg["measurement_settings"] = {
        "m": {"data_dir": "../data", "records": records, "sample_rate_hz": 9000.0,
              "shaft_speed_hz": 30.0, "monitored_teeth": 19, "units": "m s-2"}
    }  # fmt: skip
    (root / "config/config.yaml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    return run_snakemake(root, "-j1", *targets)


GOOD = [
    {"id": "h0", "file": "r0.csv", "column": "a1", "condition": "healthy"},
    {"id": "h1", "file": "r1.csv", "column": "a1", "condition": "healthy"},
]


@pytest.mark.workflow
def test_command_line_refuses_an_unknown_column_before_any_job(tree):
    records = [*GOOD, {"id": "u", "file": "r2.csv", "column": "a7", "condition": "unknown"}]
    result = _cli(tree, records, "-n", "measurements")
    assert result.returncode != 0
    assert f"{W}.records[2].column: 'a7' is not a column of " in result.stderr
    assert "Traceback" not in result.stderr and not (tree / "results").exists()


@pytest.mark.workflow
def test_command_line_job_refuses_nan_samples_without_a_traceback(tree):
    records = [*GOOD, {"id": "u", "file": "nan.csv", "column": "a1", "condition": "unknown"}]
    target = "results/measurements/m/indicators.nc"
    result = _cli(tree, records, target)
    assert result.returncode != 0
    text = result.stdout + result.stderr
    assert f"Input error: {W}.records[2].file: " in text and "sample 17 is NaN" in text
    assert "Traceback" not in text and not (tree / target).exists()


def test_a_friction_study_offers_its_off_line_of_action_signals(good):
    """x1_acceleration is refused for the thesis study but is what a friction study simulates."""
    root, settings = good
    settings["estimate"] = {"study": "thesis_friction", "signal_variable": "x1_acceleration"}
    assert load(settings, root).settings.estimate.signal_variable == "x1_acceleration"
