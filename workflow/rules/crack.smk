# Crack mechanics (beyond the thesis, issue 24).  snakemake -j2 crack_verification writes
# results/verification/ (the SIFs of our FE against the handbook, the tooth's energy check, the
# crack paths of Lewicki & Ballarini's backup ratios); not in the default target.  A study's
# growth: snakemake -j2 results/{study}/growth.nc (or crack_growth, every listed study).


include: "crack_config.smk"


rule crack_verification:
    input:
        "results/verification/sif.csv",
        "results/verification/sif_convergence.csv",
        "results/verification/sif_tooth.csv",
        "results/verification/crack_path.csv",
        "results/verification/fig_sif.png",
        "results/verification/fig_crack_path.png",


rule crack_growth:
    input:
        growth_targets(),


rule sif_strip:
    input:
        code=CRACK_VERIFICATION_CODE,
    output:
        table="results/verification/sif.csv",
        convergence="results/verification/sif_convergence.csv",
    log:
        "results/verification/logs/sif_strip.log",
    benchmark:
        "results/verification/benchmarks/sif_strip.tsv"
    conda:
        "../envs/verification.yaml"
    threads: 1
    resources:
        # peak 278 MB; 22-140 s on 2 loaded cores
        mem_mb=450,
        runtime=25,
    params:
        settings=canonical(CRACK["sif"]),
        task="sif_strip",
    message:
        "Edge-cracked strip: our FE's K_I and compliance against the handbook"
    script:
        "../scripts/crack_verification.py"


rule sif_tooth:
    input:
        code=CRACK_VERIFICATION_CODE,
    output:
        "results/verification/sif_tooth.csv",
    log:
        "results/verification/logs/sif_tooth.log",
    benchmark:
        "results/verification/benchmarks/sif_tooth.tsv"
    conda:
        "../envs/verification.yaml"
    threads: 1
    resources:
        # peak 230 MB; 13-58 s
        mem_mb=400,
        runtime=10,
    params:
        settings=canonical(CRACK["sif"]["tooth"]),
        gearbox=verification_gearbox(CRACK["sif"]["tooth"]["gear"]),
        task="sif_tooth",
    message:
        "Cracked pinion tooth: compliance increase against the energy-release integral"
    script:
        "../scripts/crack_verification.py"


rule crack_path_case:
    input:
        code=CRACK_VERIFICATION_CODE,
    output:
        "results/verification/crack_path/{path_case}.csv",
    log:
        "results/verification/logs/crack_path_{path_case}.log",
    benchmark:
        "results/verification/benchmarks/crack_path_{path_case}.tsv"
    conda:
        "../envs/verification.yaml"
    threads: 1
    resources:
        # peak 257-497 MB (a rim on a web the most); 10-110 s
        mem_mb=800,
        runtime=20,
    params:
        case="{path_case}",
        settings=canonical(CRACK["crack_path"]),
        case_settings=path_case_params,
        task="crack_path",
    message:
        "Crack path by the maximum tangential stress criterion: {wildcards.path_case}"
    script:
        "../scripts/crack_verification.py"


rule crack_path_table:
    input:
        paths=expand("results/verification/crack_path/{path_case}.csv", path_case=PATH_CASES),
        code=CRACK_VERIFICATION_CODE,
    output:
        "results/verification/crack_path.csv",
    log:
        "results/verification/logs/crack_path_table.log",
    conda:
        "../envs/verification.yaml"
    threads: 1
    resources:
        # a gather of small CSV files
        mem_mb=200,
        runtime=5,
    params:
        task="crack_path_table",
    message:
        "Gather the crack paths"
    script:
        "../scripts/crack_verification.py"


rule crack_verification_figures:
    input:
        sif="results/verification/sif.csv",
        tooth="results/verification/sif_tooth.csv",
        paths="results/verification/crack_path.csv",
        code=CRACK_VERIFICATION_CODE,
    output:
        sif="results/verification/fig_sif.png",
        paths="results/verification/fig_crack_path.png",
    log:
        "results/verification/logs/crack_figures.log",
    conda:
        "../envs/verification.yaml"
    threads: 1
    resources:
        # matplotlib, two figures
        mem_mb=400,
        runtime=5,
    params:
        gearboxes={
            case: verification_gearbox(gearbox) for case, (gearbox, _, _) in PATH_CASES.items()
        },
        task="figures",
    message:
        "Figures of the crack verification"
    script:
        "../scripts/crack_verification.py"


rule sif:
    input:
        code=stage_code("sif"),
    output:
        **stage_outputs("sif"),
    log:
        "results/{study}/logs/sif.log",
    benchmark:
        "results/{study}/benchmarks/sif.tsv"
    conda:
        "../envs/verification.yaml"
    threads: 1
    resources:
        mem_mb=stage_memory("sif"),
        runtime=15,
    params:
        study="{study}",
        settings=stage_settings("sif"),
        task="sif",
    message:
        "Finite-element SIF table of the cracked pinion tooth of study {wildcards.study}"
    script:
        "../scripts/growth.py"


rule growth:
    input:
        sif="results/{study}/sif.nc",
        stiffness="results/{study}/stiffness.nc",
        signals="results/{study}/signals.nc",
        detection="results/{study}/detection.csv",
        code=stage_code("growth"),
    output:
        **stage_outputs("growth"),
    log:
        "results/{study}/logs/growth.log",
    benchmark:
        "results/{study}/benchmarks/growth.tsv"
    conda:
        "../envs/gearcrack.yaml"
    threads: 1
    resources:
        mem_mb=stage_memory("growth"),
        runtime=5,
    params:
        study="{study}",
        settings=stage_settings("growth"),
        task="growth",
    message:
        "Crack growth by Paris' law of study {wildcards.study}"
    script:
        "../scripts/growth.py"
