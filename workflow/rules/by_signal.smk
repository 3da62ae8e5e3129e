# Beyond the thesis: the chapter-5 indicators and detection table of further signals of
# signals.nc (a study's also_analyse, e.g. y1_acceleration, what an accelerometer measures).


wildcard_constraints:
    variable="[A-Za-z0-9_]+",


rule indicators_by_signal:
    input:
        signals="results/{study}/signals.nc",
    output:
        residuals="results/{study}/by_signal/{variable}/residuals.nc",
        indicators="results/{study}/by_signal/{variable}/indicators.nc",
        detection_csv="results/{study}/by_signal/{variable}/detection.csv",
        detection_md="results/{study}/by_signal/{variable}/detection.md",
    log:
        "results/{study}/logs/by_signal/{variable}.log",
    benchmark:
        "results/{study}/benchmarks/by_signal/{variable}.tsv"
    conda:
        "../envs/gearcrack.yaml"
    threads: 1
    resources:
        mem_mb=indicators_mem_mb,
        runtime=5,
    params:
        study="{study}",
        settings=study_settings("analysis", replace=with_signal_variable),
    message:
        "Indicators and detection levels of {wildcards.variable}, study {wildcards.study}"
    script:
        "../scripts/indicators.py"
