"""The paper's published numbers and claims as data: config/paper.yaml, parsed and checked.

paper.yaml is a tree by artifact. A mapping with a ``rule`` field is one claim the report
judges; its key is its dotted path in the tree (a list item names its own ``key``). Every
other value is a number the aggregation steps read (a run setting, a reading such as
``min_ratio``), never judged. docs/report.md describes the fields; in short:

  where         the place in the paper ("Table I", "Fig. 5(c)", "text, Sec. V")
  says          what the paper states, in its words (a number's quantity, a claim's text)
  value, err    the printed number and its "+-" (when printed)
  pm            what that "+-" (or its absence) means: a key of ``PM_KINDS``
  rule          the rule that judges it: a key of ``granular1d.report.verdicts.RULES``
  from          where ours comes from: {input: {table, row}}, `row` a column = value filter
                (a list of values matches any of them; no `row`: every row of the table)
  args          the rule's parameters (thresholds, column names, adopted readings)
  alternatives  readings the scan may hide; `doubtful` says why
  section       the artifact whose section shows it (default: the key's first part)

``load`` stops at the first bad entry with a ``ClaimError`` naming it: an unknown rule or
"+-" kind, a table or column no pipeline step writes (``tables``: workflow/tables.yaml), an
argument the rule does not take, a duplicate key (also a duplicate mapping key in the YAML).
``numbers`` strips the report's fields, so the aggregation steps read the published numbers
exactly as before claims became data (their Snakemake params, and so their outputs, stay).
"""

from dataclasses import dataclass, field


from ..pipeline import yamlfile
from ..errors import ConfigError

PM_KINDS = {
    "mean": "error of the mean",
    "spread": "rms spread of the instantaneous value, not an error of the mean",
    "digits": "printed digits only (rounding half-unit)",
    "window": "read from a fit over a window the paper does not state",
    "law": "exact value of a law",
    "claim": "a qualitative claim",
}
# Fields of a claim entry that only the report reads (stripped by ``numbers``).
REPORT_FIELDS = {"where", "says", "pm", "rule", "from", "args", "section", "key", "printed"}


class ClaimError(ValueError):
    """Bad claim data in config/paper.yaml (the message names the entry)."""


@dataclass(frozen=True)
class Claim:
    key: str
    where: str
    says: str
    pm: str
    rule: str
    inputs: dict  # {input name: {"table": stem, "row": {column: value or [values]}}}
    args: dict = field(default_factory=dict)
    value: object = None
    err: float | None = None
    alternatives: tuple = ()
    doubtful: str = ""
    section: str = ""
    entry: dict = field(default_factory=dict, repr=False)  # the yaml mapping as written

    @property
    def printed(self):
        """The paper's number as printed ("0.15 ± 0.05", "16", or its words)."""
        if self.value is None:
            return self.entry.get("printed", self.says)
        text = self.entry.get("printed", f"{self.value:g}")
        return f"{text} ± {self.err:g}" if self.err is not None else text


def read_tree(path):
    """The paper.yaml tree, read strictly (granular1d.pipeline.yamlfile: a key given twice is
    refused); ClaimError naming the file and line."""
    try:
        return yamlfile.load(path)
    except ConfigError as err:
        raise ClaimError(str(err)) from None


def _entries(node, prefix=""):
    """(key, mapping) of every claim entry in the tree, in file order."""
    if isinstance(node, dict):
        if "rule" in node:
            yield prefix, node
            return
        for name, sub in node.items():
            yield from _entries(sub, f"{prefix}.{name}" if prefix else str(name))
    elif isinstance(node, list):
        for item in node:
            if isinstance(item, dict) and "rule" in item:
                if "key" not in item:
                    raise ClaimError(f"{prefix}: a list item with a rule needs a `key`")
                yield f"{prefix}.{item['key']}", item


def _fail(key, message):
    raise ClaimError(f"config/paper.yaml, claim {key}: {message}")


def parse(tree, tables, rules, sections=None):
    """Every claim of a paper.yaml tree, checked (module docstring). `tables`: {stem:
    [columns]}; `rules`: {name: rule} with ``rule.params`` (its argument names, required
    ones in ``rule.required``) and ``rule.reads(args)`` ({input: [columns]}); `sections`:
    artifact names a claim may be shown under (None: any)."""
    claims, seen = [], set()
    for key, entry in _entries(tree):
        if key in seen:
            _fail(key, "duplicate key")
        seen.add(key)
        for name in ("where", "says", "pm", "rule"):
            if not isinstance(entry.get(name), str) or not entry[name]:
                _fail(key, f"`{name}` missing (a non-empty string)")
        if entry["pm"] not in PM_KINDS:
            _fail(key, f"unknown \"+-\" kind pm: {entry['pm']!r}; one of {', '.join(PM_KINDS)}")
        rule = rules.get(entry["rule"])
        if rule is None:
            _fail(key, f"unknown rule {entry['rule']!r}; one of {', '.join(sorted(rules))}")
        args = dict(entry.get("args") or {})
        unknown = set(args) - set(rule.params)
        if unknown:
            _fail(key, f"rule {entry['rule']} takes no argument {', '.join(sorted(unknown))} "
                       f"(it takes {', '.join(rule.params) or 'none'})")
        missing = set(rule.required) - set(args)
        if missing:
            _fail(key, f"rule {entry['rule']} needs argument(s) {', '.join(sorted(missing))}")
        inputs = entry.get("from") or {}
        if not isinstance(inputs, dict):
            _fail(key, "`from` must map input names to {table, row}")
        reads = rule.reads(args)
        for name, columns in reads.items():
            spec = inputs.get(name)
            if not isinstance(spec, dict) or "table" not in spec:
                _fail(key, f"rule {entry['rule']} reads input {name!r}: give from.{name}.table")
            table = spec["table"]
            if table not in tables:
                _fail(key, f"from.{name}: no pipeline step writes table {table!r} "
                           "(workflow/tables.yaml)")
            for column in [*columns, *(spec.get("row") or {})]:
                if column not in tables[table]:
                    _fail(key, f"from.{name}: table {table} has no column {column!r} "
                               "(workflow/tables.yaml)")
        extra = set(inputs) - set(reads)
        if extra:
            _fail(key, f"rule {entry['rule']} reads no input {', '.join(sorted(extra))}")
        section = entry.get("section") or key.split(".")[0]
        if sections is not None and section not in sections:
            _fail(key, f"section {section!r} is no artifact (workflow/artifacts.yaml)")
        claims.append(Claim(
            key=key, where=entry["where"], says=entry["says"], pm=entry["pm"],
            rule=entry["rule"], inputs=inputs, args=args,
            value=entry.get("value", entry.get("alpha")), err=entry.get("err"),
            alternatives=tuple(entry.get("alternatives") or ()),
            doubtful=entry.get("doubtful", ""), section=section, entry=entry))
    return claims


def load(path, tables_path, sections=None):
    """Claims of a paper.yaml file against the table schema of a workflow/tables.yaml."""
    from .verdicts import RULES  # the rules know the claims, not the other way round

    tables = yamlfile.load(tables_path)
    return parse(read_tree(path), tables, RULES, sections)


def _numbers_of_claim(entry):
    kept = {f: numbers(x) for f, x in entry.items() if f not in REPORT_FIELDS}
    return kept["value"] if set(kept) == {"value"} else kept


def numbers(node):
    """The tree without the report's fields: what the aggregation steps read. A claim entry
    left with nothing but its `value` is that number; one left empty disappears."""
    if isinstance(node, list):
        return [_numbers_of_claim(v) if isinstance(v, dict) and "rule" in v else numbers(v)
                for v in node]
    if not isinstance(node, dict):
        return node
    out = {}
    for k, v in node.items():
        v = _numbers_of_claim(v) if isinstance(v, dict) and "rule" in v else numbers(v)
        if v != {} or not isinstance(node[k], dict) or "rule" not in node[k]:
            out[k] = v
    return out
