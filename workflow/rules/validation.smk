# Stage 5: our numbers beside the thesis's (validation.csv / validation.md).


rule validation:
    input:
        unpack(validation_inputs),
    output:
        csv="results/{study}/validation.csv",
        md="results/{study}/validation.md",
    log:
        "results/{study}/logs/validation.log",
    benchmark:
        "results/{study}/benchmarks/validation.tsv"
    conda:
        "../envs/gearcrack.yaml"
    params:
        study="{study}",
        settings=study_settings("analysis", "validation"),
        companion=companion_study,
        companion_settings=companion_settings,
    message:
        "Validate study {wildcards.study} against the thesis"
    script:
        "../scripts/validation.py"
