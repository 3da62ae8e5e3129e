# Stage 4: residual signals, time- and frequency-domain indicators and the earliest-detection
# table (thesis ch. 5); the indicators with the thesis's Method 1 variant for the validation.


rule indicators:
    input:
        signals="results/{study}/signals.nc",
    output:
        residuals="results/{study}/residuals.nc",
        indicators="results/{study}/indicators.nc",
        thesis_variant="results/{study}/indicators_thesis_variant.nc",
        detection_csv="results/{study}/detection.csv",
        detection_md="results/{study}/detection.md",
    log:
        "results/{study}/logs/indicators.log",
    benchmark:
        "results/{study}/benchmarks/indicators.tsv"
    conda:
        "../envs/gearcrack.yaml"
    threads: 1
    resources:
        mem_mb=indicators_mem_mb,
        runtime=5,  # at most 6.9 s
    params:
        study="{study}",
        settings=study_settings("analysis"),
    message:
        "Residual signals, indicators and detection levels of study {wildcards.study}"
    script:
        "../scripts/indicators.py"
