"""Fault kinds beyond the crack: FE verification and identification (rules in faults.smk).

``params.task`` says which: ``classify`` (noisy campaigns of every kind's study, the classifier,
its confusion, accuracy and decisive indicators), ``detection`` (every kind's detection table
side by side), ``identification_figures``, ``fe`` (one gear and kind), ``gather``,
``convergence``, ``fe_figure``.
"""

import time

import xarray as xr

from gearcrack import io
from gearcrack.study.settings import StageSettings, section

log = io.rule_log(snakemake.log[0], f"faults {snakemake.params.task}")
start = time.perf_counter()
params = snakemake.params
task = params.task


def sections():
    return StageSettings.from_json("fault_identification", params.settings["sections"])


if task == "classify":
    from gearcrack.signals import fault_identification as fid

    ident = params.settings["identification"]
    stage = sections()
    kinds = params.settings["kinds"]
    signals = {
        kind: xr.load_dataset(path)
        for kind, path in zip(kinds, snakemake.input.signals, strict=True)
    }
    confusion, accuracy, decisions = [], [], []
    classes = ["healthy", *kinds]
    for snr in ident["snr_db"]:
        parts = {}
        for role, seed, count in (
            ("train", ident["train_seed"], ident["training_realizations"]),
            ("test", ident["test_seed"], ident["realizations"]),
        ):
            parts[role] = fid.combine(
                [
                    fid.campaign_records(
                        kind,
                        signals[kind],
                        stage.analysis,
                        stage.noise,
                        snr_db=snr,
                        realizations=count,
                        seed=seed,
                        smallest_percent=ident["smallest_level_percent"],
                        profile=(ident["profile_teeth"], ident["profile_bins_per_tooth"]),
                    )
                    for kind in kinds
                ]
            )
        forest = fid.fit_classifier(parts["train"], ident["trees"], ident["train_seed"])
        kind, band = fid.predict(forest, parts["test"])
        confusion += fid.confusion_rows(snr, parts["test"], kind, classes)
        rows = fid.accuracy_rows(snr, parts["test"], kind, band)
        accuracy += rows
        log.info(
            "%g dB: %d training, %d test records; %s",
            snr,
            len(parts["train"].kind),
            len(parts["test"].kind),
            ", ".join(
                f"{r['severity_band']} {r['accuracy']:.3f} (kind {r['kind_accuracy']:.3f})"
                for r in rows
            ),
        )
        if snr == ident["importance_snr_db"]:
            decisions = fid.decision_rows(
                snr,
                forest,
                parts["test"],
                classes,
                top=ident["top_indicators"],
                seed=ident["test_seed"],
            )
    io.write_rows_csv(
        confusion, snakemake.output.confusion, ("snr_db", "true_kind", "predicted_kind", "count")
    )
    io.write_rows_csv(
        accuracy,
        snakemake.output.accuracy,
        ("snr_db", "severity_band", "accuracy", "kind_accuracy", "records"),
    )
    io.write_rows_csv(
        decisions,
        snakemake.output.decisions,
        (
            "snr_db",
            "true_kind",
            "rank",
            "indicator",
            "accuracy_drop",
            "forest_importance",
            "kind_accuracy",
        ),
    )
elif task == "detection":
    from gearcrack.signals import fault_tables

    kinds = params.kinds
    tables = {
        kind: io.read_rows_csv(path)
        for kind, path in zip(kinds, snakemake.input.detection, strict=True)
    }
    rows, lines = fault_tables.side_by_side(tables)
    io.write_rows_csv(rows, snakemake.output.csv, ("signal", "indicator", *kinds))
    io.write_lines(lines, snakemake.output.md)
elif task == "identification_figures":
    from gearcrack.plotting import fig_fault_identification as fig

    kinds = params.kinds
    stiffness = {
        k: xr.load_dataset(p) for k, p in zip(kinds, snakemake.input.stiffness, strict=True)
    }
    indicators = {
        k: xr.load_dataset(p) for k, p in zip(kinds, snakemake.input.indicators, strict=True)
    }
    confusion = io.read_rows_csv(snakemake.input.confusion)
    io.save_figure(fig.stiffness_figure(stiffness), snakemake.output.stiffness)
    io.save_figure(fig.signature_figure(indicators), snakemake.output.signatures)
    io.save_figure(fig.confusion_figure(confusion), snakemake.output.confusion)
elif task in ("fe", "convergence"):
    from gearcrack.study import fault_verification as fv

    settings = params.settings
    if task == "fe":
        nodes = section("stiffness").quadrature_nodes  # the models' quadrature: a study's
        rows = fv.fe_rows(params.gear, params.kind, settings, nodes)
        io.write_rows_csv(rows, snakemake.output[0], fv.FE_FIELDS)
    else:
        rows = fv.convergence_rows(params.gear, settings)
        io.write_rows_csv(rows, snakemake.output[0], fv.CONVERGENCE_FIELDS)
elif task == "gather":
    from gearcrack.study import fault_verification as fv

    rows = [row for path in snakemake.input for row in io.read_rows_csv(path)]
    io.write_rows_csv(rows, snakemake.output[0], fv.FE_FIELDS)
elif task == "fe_figure":
    from gearcrack.plotting import fig_fault_fe

    io.save_figure(
        fig_fault_fe.make_figure(io.read_rows_csv(snakemake.input.fe)), snakemake.output[0]
    )
else:
    raise ValueError(f"unknown faults task {task!r}")
log.info("done in %.1f s", time.perf_counter() - start)
