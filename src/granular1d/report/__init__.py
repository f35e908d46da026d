"""The comparison report: the paper's claims as data, verdicts, rows, rendering."""
