# The comparison report: every published number and claim of config/paper.yaml beside ours
# with a verdict, from the result files only (granular1d.report). A claim whose table is
# not made yet is "not run"; the onset sweep's table is read when `snakemake onset` made it.

# The Jinja2 templates of the installed package: a layout edit reruns the report.
REPORT_TEMPLATES = [str(p) for p in sorted(TEMPLATES.glob("report.*.j2"))]


rule report:
    input:
        report_inputs,
        paper=PAPER_YAML,
        tables=TABLES_YAML,
        artifacts=workflow.source_path("../artifacts.yaml"),
        templates=REPORT_TEMPLATES,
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
        fidelity=FIDELITY,
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/report.py"
