"""The artifact registry, workflow/artifacts.yaml: one entry per artifact, named as its rule,
with its outputs under results/{fidelity}/ and what it shows.

`rule all`, the report's sections and `granular1d artifacts` are made from it, and the
Snakefile holds the rules to it before any job (check): a new figure cannot be left out of
the default target, or out of Snakemake's report for want of a caption, without a word.
"""

import os
from pathlib import Path

from ..errors import ConfigError
from . import yamlfile

REGISTRY = "workflow/artifacts.yaml"
# Where an artifact's outputs go; a rule writing there must be in the registry.
FOLDERS = ("figures/", "tables/", "report/")


def load(path=REGISTRY):
    """{name: {"outputs": [path, ...], "shows": text}} of the registry, read strictly;
    ConfigError naming the file and the entry."""
    registry = yamlfile.load(path)
    if not isinstance(registry, dict) or not registry:
        raise ConfigError(f"{path}: a mapping of artifact names to entries expected")
    for name, entry in registry.items():
        keys = sorted(entry) if isinstance(entry, dict) else None
        if keys != ["outputs", "shows"]:
            raise ConfigError(f"{path}: {name}: keys {keys}; allowed: exactly outputs "
                              "(paths under results/{fidelity}/) and shows (one line)")
        outputs, shows = entry["outputs"], entry["shows"]
        if not isinstance(shows, str) or not shows.strip():
            raise ConfigError(f"{path}: {name}.shows: one line of text expected")
        if (not isinstance(outputs, list) or not outputs
                or not all(isinstance(o, str) and o.startswith(FOLDERS) for o in outputs)):
            raise ConfigError(f"{path}: {name}.outputs: a list of paths under "
                              f"{', '.join(FOLDERS)} expected")
    return registry


def text(registry):
    """What `granular1d artifacts` prints: per artifact its name and what it shows, then
    its outputs, one line each."""
    width = max(map(len, registry))
    lines = []
    for name, entry in registry.items():
        lines.append(f"{name:{width}s}  {entry['shows']}")
        lines += [f"{'':{width}s}    {path}" for path in entry["outputs"]]
    return "\n".join(lines)


def rule_outputs(rules, results):
    """{rule: {output path under `results`: its caption file or None}} of Snakemake's rules
    (`workflow.rules`), the `written` that check takes."""
    def caption(path):
        flag = path.flags.get("report")
        source = flag.caption if flag else None
        return os.path.relpath(source.get_path_or_uri(secret_free=True)) if source else None

    return {rule.name: {str(f).removeprefix(f"{results}/"): caption(f) for f in rule.output}
            for rule in rules}


def check(registry, written, exempt=()):
    """Hold the rules to the registry; ConfigError listing every problem.

    `written`: {rule: {output path under results/{fidelity}/: caption file or None}}, every
    rule of the workflow. Each artifact has a rule writing exactly its outputs, a caption
    file for each figure (PNG) it draws; every other rule writing under FOLDERS is in
    `exempt` (rules only a non-default target such as `referee` builds)."""
    problems = []
    for name, entry in registry.items():
        if name not in written:
            problems.append(f"{name}: no rule of that name (an artifact is named as its rule)")
            continue
        if sorted(entry["outputs"]) != sorted(written[name]):
            problems.append(f"{name}.outputs differ from rule {name}'s: "
                            f"{sorted(entry['outputs'])} against {sorted(written[name])}")
        for path, caption in written[name].items():
            if not (path.startswith("figures/") and path.endswith(".png")):
                continue
            if caption is None:
                problems.append(f"rule {name}: {path} has no caption: write "
                                f"workflow/report/{Path(path).stem}.rst and wrap the output "
                                f"as report(out({path!r}), caption=\"../report/"
                                f"{Path(path).stem}.rst\", category=\"Figures\")")
            elif not Path(caption).is_file():
                problems.append(f"rule {name}: caption {caption} of {path}: no such file")
    for rule, outputs in written.items():
        mine = sorted(p for p in outputs if p.startswith(FOLDERS))
        if mine and rule not in registry and rule not in exempt:
            problems.append(f"rule {rule} writes {', '.join(mine)} but is no artifact: add "
                            "it (outputs, shows) to the registry, or `rule all` and the "
                            "report leave it out")
    if problems:
        raise ConfigError(f"{REGISTRY}: " + "; ".join(problems))
