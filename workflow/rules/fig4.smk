# Fig. 4: the centre of mass of the rigid inelastic gas (panels a-c and the text's
# variant), its density profiles, and the table of steady values with clump verdicts.

FIG4_CASES = {panel: case_of("fig4", case) for panel, case in
              (("a", "a_reflecting"), ("b", "b_stochastic"), ("c", "c_stochastic"),
               ("variant", "variant"), ("variant_e0.005", "variant_e0.005"),
               ("variant_e1e-5", "variant_e1e-5"))}
if config["scenes"]["fig4"]["params"].get("hist_bins", 100) % 10:
    raise WorkflowError("config: scenes.fig4.params.hist_bins: must be a multiple of 10 "
                        "(the table counts the particles in the right-most tenth of the box)")


rule fig4:
    input:
        runs=run_files("fig4"),
    output:
        csv=out("tables/fig4.csv"),
        meta=out("tables/fig4.provenance.json"),
        png=report(out("figures/fig4.png"), caption="../report/fig4.rst", category="Figures"),
        pdf=out("figures/fig4.pdf"),
    log:
        out("logs/fig4.log"),
    benchmark:
        out("benchmarks/fig4.tsv")
    params:
        panels=FIG4_CASES,
        paper=PAPER["fig4"],
        fidelity=FIDELITY,
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/fig4.py"
