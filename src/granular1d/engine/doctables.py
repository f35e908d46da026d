"""The docs' tables of the registries, written from them: edit the registry, not the table.

docs/data.md's observables, datasets and counts come from `granular1d.engine.observe` (units
spelt out per engine by `granular1d.engine.units`), docs/model.md's thermostats from
`granular1d.engine.walls`. Each table sits between the lines
`<!-- begin NAME (python -m granular1d.engine.doctables) -->` and `<!-- end NAME -->`.
`python -m granular1d.engine.doctables` rewrites them; with `--check` it changes nothing and exits
1 naming the stale ones (tests/test_registry.py runs the check).
"""

import argparse
import sys
from pathlib import Path

from . import observe, walls
from .units import dataset_attrs

ROOT = Path(__file__).resolve().parents[3]  # the repository holding this package


def _engines(engines):
    return "both" if set(engines) == set(observe.BOTH) else ", ".join(engines)


def _table(header, rows):
    def line(cells):
        return "| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |"
    return "\n".join([line(header), "|" + "---|" * len(header)] + [line(r) for r in rows])


def _names(names):
    return ", ".join(f"`{n}`" for n in names)


def observables_table():
    rows = []
    for name, o in observe.OBSERVABLES.items():
        writes = [_names(observe.series_of(name))] if observe.series_of(name) else []
        if observe.attrs_of(name):
            writes.append(f"attributes {_names(observe.attrs_of(name))}")
        rows.append((f"`{name}`", _engines(o.engines), o.sampled, "; ".join(writes), o.meaning))
    return _table(("observable", "engines", "sampled", "writes", "what it records"), rows)


def datasets_table():
    rows = []
    for name, d in observe.DATASETS.items():
        units = [dataset_attrs(e, name)["unit"] if e in d.engines else "-"
                 for e in observe.BOTH]
        if d.attr:
            kind = "attribute (per segment: series)"
        else:
            kind = ("time series" if name in observe.TIME_SERIES else
                    "final state" if name in observe.FINAL_STATE else "series")
        rows.append((f"`{name}`", _engines(d.engines), kind, *units, d.description))
    return _table(("dataset", "engines", "kind", "unit (rigid)", "unit (soft)",
                   "description"), rows)


def counts_table():
    rows = [(f"`count_{name}`", _engines(engines), unit, meaning)
            for name, (engines, unit, meaning) in observe.COUNTS.items()]
    return _table(("attribute", "engines", "unit", "meaning"), rows)


def thermostats_table():
    rows = [(f"`{name}`", t.law, _names(t.params) or "-", _engines(t.engines), t.label,
             "yes" if t.emits else "no", "yes" if t.adaptive else "no",
             f"`count_{t.event}`" if t.event else "-")
            for name, t in walls.THERMOSTATS.items()]
    return _table(("name", "law", "parameters", "engines", "label", "event per wall hit",
                   "soft: adaptive h", "boundary event (count)"), rows)


# name: (file under the repository, the table from its registry)
TABLES = {
    "observables": ("docs/data.md", observables_table),
    "datasets": ("docs/data.md", datasets_table),
    "counts": ("docs/data.md", counts_table),
    "thermostats": ("docs/model.md", thermostats_table),
}


def rewrite(text, name, table):
    """`text` with table `name` between its markers replaced by `table`."""
    begin = f"<!-- begin {name} (python -m granular1d.engine.doctables) -->\n"
    end = f"<!-- end {name} -->"
    head, found, rest = text.partition(begin)
    _, found_end, tail = rest.partition(end)
    if not (found and found_end):
        raise ValueError(f"no lines {begin.strip()!r} ... {end!r}")
    return f"{head}{begin}{table}\n{end}{tail}"


def stale(root=ROOT):
    """'file: table' of every table that differs from its registry."""
    out = []
    for name, (path, make) in TABLES.items():
        text = (Path(root) / path).read_text()
        if rewrite(text, name, make()) != text:
            out.append(f"{path}: {name}")
    return out


def write(root=ROOT):
    """Rewrite every table from its registry; the 'file: table' of those that changed."""
    changed = stale(root)
    for name, (path, make) in TABLES.items():
        file = Path(root) / path
        file.write_text(rewrite(file.read_text(), name, make()))
    return changed


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python -m granular1d.engine.doctables",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="change nothing; exit 1 naming the tables that are stale")
    parser.add_argument("--root", type=Path, default=ROOT,
                        help="the repository (default: the one holding this package)")
    args = parser.parse_args(argv)
    names = stale(args.root) if args.check else write(args.root)
    for name in names:
        print(f"{'stale' if args.check else 'rewritten'}: {name}")
    return 1 if args.check and names else 0


if __name__ == "__main__":
    sys.exit(main())
