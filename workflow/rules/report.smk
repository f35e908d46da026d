# The comparison report: every published number beside ours with a verdict, from the
# result files only (granular1d.report). Artifacts whose rules are not in the workflow yet
# are shown as "not yet run".

# Rules whose outputs the report reads, when the workflow has them.
REPORT_SOURCES = ("fig1", "fig2", "table1", "gaussian_wall", "table2", "table2_windows", "fig3",
                  "local_slope", "eq17", "velocity_dist", "wall_particle", "fig4", "fig5",
                  "fig6", "energy_loading")
# Costly sections run by the paper profile; read whenever present, waited for in paper only.
PAPER_SECTIONS = ("error_vs_cost", "stability")


def report_inputs(wildcards):
    names = [n for n in REPORT_SOURCES if rules.has(n)]
    if FIDELITY == "paper":
        names += [n for n in PAPER_SECTIONS if rules.has(n)]
    return [path for n in names for path in getattr(rules, n).output]


rule report:
    input:
        report_inputs,
    output:
        md=out("report/report.md"),
        html=report(out("report/report.html"), caption="../report/report.rst",
                    category="Report"),
    log:
        out("logs/report.log"),
    benchmark:
        out("benchmarks/report.tsv")
    params:
        paper=PAPER,
        fidelity=FIDELITY,
    script:
        "../scripts/report.py"
