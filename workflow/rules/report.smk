# The comparison report: every published number and claim of config/paper.yaml beside ours
# with a verdict, from the result files only (granular1d.report.render). A claim whose table is
# not made yet is "not run"; the onset sweep's table is read when `snakemake onset` made it.

# The Jinja2 templates of the installed package, by their contents (a param, not an input:
# their path moves with the package): a layout edit reruns the report.
REPORT_TEMPLATES = hashlib.sha256(b"".join(p.read_bytes()
                                          for p in sorted(TEMPLATES.glob("report.*.j2")))).hexdigest()


rule report:
    input:
        report_inputs,
        # relative to the working directory (the checkout): Snakemake records input paths,
        # and an absolute one would rerun the report in a moved or copied checkout
        paper="config/paper.yaml",
        tables="workflow/tables.yaml",
        artifacts="workflow/artifacts.yaml",
    output:
        md=out("report/report.md"),
        html=report(out("report/report.html"), caption="../report/report.rst",
                    category="Report"),
    log:
        out("logs/report.log"),
    benchmark:
        out("benchmarks/report.tsv")
    params:
        templates=REPORT_TEMPLATES,
        fidelity=FIDELITY,
    threads: 1
    resources:
        **AGGREGATE,
    script:
        "../scripts/report.py"
