"""YAML as the project reads it: a key given twice is refused, and numbers are read as
physicists write them.

PyYAML's safe loader keeps the last of two equal keys without a word, and reads YAML 1.1
floats, which need a dot: `5e1` and `1e-7` become strings. This loader refuses the first
and reads the second as floats (YAML 1.2's rule); used for config/config.yaml,
config/paper.yaml, `--configfile` files (workflow/rules/common.smk) and the CLI's `--set`.
"""

import re

import yaml

from ..errors import ConfigError

_BASE = getattr(yaml, "CSafeLoader", yaml.SafeLoader)  # the C parser where it is built


class DuplicateKeyError(yaml.constructor.ConstructorError):
    """A mapping gives one key twice (a YAML error: the mark names the line)."""


class Loader(_BASE):
    """SafeLoader that refuses duplicate keys and reads 5e1, 1E-7, -2e+3 as floats."""

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue  # `<<: *anchor` merges are meant to be overridden
            key = self.construct_object(key_node, deep=True)
            try:
                first = seen.setdefault(key, key_node.start_mark)
            except TypeError:
                continue  # an unhashable key: construct_mapping itself refuses it
            if first is not key_node.start_mark:
                raise DuplicateKeyError(
                    f"while reading a mapping (line {node.start_mark.line + 1})", None,
                    f"key {key!r} given twice ({_at(first)} and {_at(key_node.start_mark)}); "
                    "YAML would keep only the last: remove one", key_node.start_mark)
        return super().construct_mapping(node, deep)


# YAML 1.2 floats without a dot (1e9, 5E-3); YAML 1.1's own rule needs one
Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float", re.compile(r"^[-+]?[0-9][0-9_]*[eE][-+]?[0-9]+$"),
    list("-+0123456789"))


def loads(text, name="<string>"):
    """The data of a YAML text; ConfigError naming `name`, the line and the key."""
    try:
        return yaml.load(text, Loader=Loader)
    except yaml.YAMLError as err:
        raise ConfigError(f"{name}: {_one_line(err)}") from None


def load(path):
    """The data of a YAML file; ConfigError naming the file (unreadable, bad YAML, a key
    given twice)."""
    try:
        with open(path, encoding="utf-8") as handle:
            text = handle.read()
    except OSError as err:
        raise ConfigError(f"{path}: cannot read: {err.strerror or err}") from None
    return loads(text, str(path))


def _at(mark):
    return f"line {mark.line + 1} column {mark.column + 1}"


def _one_line(err):
    mark = getattr(err, "problem_mark", None)
    problem = getattr(err, "problem", None) or str(err)
    where = f"line {mark.line + 1}: " if mark is not None else ""
    return f"{where}{problem}"
