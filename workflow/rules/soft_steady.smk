# The inelastic steady state of the soft gas (rho = 0.2): Fig. 5 (profiles, mean T and
# where the steady state starts), Fig. 6 (exponential T profiles) and the energy loading
# of the two thermostats. fig6 and energy_loading average over fig5's steady windows.

FIG5_PANELS = {
    panel: case_of("fig5", case)
    for panel, case in zip("abcdef", [f"{th}_gamma{g}" for th in ("nh", "stochastic")
                                       for g in ("0.001", "0.01", "0.1")])
}


rule fig5:
    input:
        runs=run_files("fig5"),
    output:
        csv=out("tables/fig5.csv"),
        meta=out("tables/fig5.provenance.json"),
        profiles=out("tables/fig5_profiles.csv"),
        profiles_meta=out("tables/fig5_profiles.provenance.json"),
        claims=out("tables/fig5_claims.csv"),
        claims_meta=out("tables/fig5_claims.provenance.json"),
        png=report(out("figures/fig5.png"), caption="../report/fig5.rst", category="Figures"),
        pdf=out("figures/fig5.pdf"),
        running_png=report(out("figures/fig5_running_T.png"),
                           caption="../report/fig5_running_T.rst", category="Figures"),
        running_pdf=out("figures/fig5_running_T.pdf"),
    log:
        out("logs/fig5.log"),
    benchmark:
        out("benchmarks/fig5.tsv")
    params:
        panels=FIG5_PANELS,
        paper=PAPER["fig5"],
        steady=config["scenes"]["fig5"]["fit"],
        fidelity=FIDELITY,
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/fig5.py"


rule fig5_exponent:
    # Fig. 5 (e) with the dissipation exponent 3/2 beside the adopted 1/2 (the reading's
    # evidence): mean T, profiles and their exponential decay lengths.
    input:
        half=case_files("fig5", "stochastic_gamma0.01"),
        three_halves=run_files("fig5_exponent"),
    output:
        csv=out("tables/fig5_exponent.csv"),
        meta=out("tables/fig5_exponent.provenance.json"),
        png=report(out("figures/fig5_exponent.png"), caption="../report/fig5_exponent.rst",
                   category="Figures"),
        pdf=out("figures/fig5_exponent.pdf"),
    log:
        out("logs/fig5_exponent.log"),
    benchmark:
        out("benchmarks/fig5_exponent.tsv")
    params:
        steady=config["scenes"]["fig5"]["fit"],
        paper=PAPER["fig5"]["stochastic_gamma_0.01_T"],
        fidelity=FIDELITY,
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/fig5_exponent.py"


rule fig6:
    input:
        runs=run_files("fig5"),
        fig5=rules.fig5.output.csv,
    output:
        csv=out("tables/fig6.csv"),
        meta=out("tables/fig6.provenance.json"),
        png=report(out("figures/fig6.png"), caption="../report/fig6.rst", category="Figures"),
        pdf=out("figures/fig6.pdf"),
    log:
        out("logs/fig6.log"),
    benchmark:
        out("benchmarks/fig6.tsv")
    params:
        cases=[case_of("fig5", c) for c in ("nh_gamma0.01", "stochastic_gamma0.01")],
        x_range=config["scenes"]["fig5"]["fit"]["fig6_x_range"],
        paper=PAPER["fig6"],
        fidelity=FIDELITY,
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/fig6.py"


rule energy_loading:
    input:
        runs=run_files("fig5"),
        fig5=rules.fig5.output.csv,
    output:
        csv=out("tables/energy_loading.csv"),
        meta=out("tables/energy_loading.provenance.json"),
        ratio=out("tables/energy_loading_ratio.csv"),
        ratio_meta=out("tables/energy_loading_ratio.provenance.json"),
        png=report(out("figures/energy_loading.png"), caption="../report/energy_loading.rst",
                   category="Figures"),
        pdf=out("figures/energy_loading.pdf"),
    log:
        out("logs/energy_loading.log"),
    benchmark:
        out("benchmarks/energy_loading.tsv")
    params:
        paper=PAPER["energy_loading"],
        fidelity=FIDELITY,
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/energy_loading.py"
