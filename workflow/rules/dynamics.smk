# Stages 2-3: Fourier fit of k_t (eqs 4.8-4.9) and the 6-DOF simulation, one job per chunk of
# dynamics.levels_per_job crack levels (a chunk is named by its first and last crack id).


rule simulate:
    input:
        stiffness="results/{study}/stiffness.nc",
    output:
        "results/{study}/signals/{chunk}.nc",
    log:
        "results/{study}/logs/simulate/{chunk}.log",
    benchmark:
        "results/{study}/benchmarks/simulate/{chunk}.tsv"
    conda:
        "../envs/gearcrack.yaml"
    threads: 1
    resources:
        mem_mb=simulate_mem_mb,
        runtime=10,  # at most 49 s (36 levels of the batched ode15s emulation)
    params:
        study="{study}",
        settings=study_settings("gearbox", "fourier", "dynamics", "record"),
        cracks=chunk_cracks,
    message:
        "Simulate crack levels {wildcards.chunk} of study {wildcards.study}"
    script:
        "../scripts/simulate.py"


rule gather_signals:
    input:
        stiffness="results/{study}/stiffness.nc",
        chunks=chunk_signals,
    output:
        signals="results/{study}/signals.nc",
        fourier="results/{study}/fourier.nc",
    log:
        "results/{study}/logs/gather_signals.log",
    benchmark:
        "results/{study}/benchmarks/gather_signals.tsv"
    conda:
        "../envs/gearcrack.yaml"
    threads: 1
    resources:
        mem_mb=gather_signals_mem_mb,
        runtime=5,  # at most 3.2 s
    params:
        study="{study}",
        settings=study_settings(),
    message:
        "Gather the signals and Fourier fits of study {wildcards.study}"
    script:
        "../scripts/gather_signals.py"
