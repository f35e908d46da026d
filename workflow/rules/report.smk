# The comparison report: every published number beside ours with a verdict, from the
# result files only (granular1d.report). Artifacts whose rules are not in the workflow yet
# are shown as "not yet run".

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
        code=code_of("report"),
        paper=PAPER,
        fidelity=FIDELITY,
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/report.py"
