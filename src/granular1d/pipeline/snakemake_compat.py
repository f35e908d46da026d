"""Work-arounds for Snakemake bugs the pipeline meets, each with its upstream issue.

quote_script_interpreter: a `script:` rule runs `{py_exec} {fname:q}` through the shell
with the interpreter path unquoted, so a checkout (and its .venv) under a path with a
space fails every script rule with "Is a directory", exit 126 (snakemake/snakemake#2645,
open in 9.27). The Snakefile calls it; it quotes the path, and does nothing once
Snakemake quotes it itself.
"""

from snakemake import script as _script

_UNQUOTED = "{py_exec} "


def quote_script_interpreter():
    """Quote the interpreter of Python `script:` rules (idempotent)."""
    cls = _script.PythonScript
    if getattr(cls._execute_cmd, "_quotes_interpreter", False):
        return
    original = cls._execute_cmd

    def _execute_cmd(self, cmd, **kwargs):
        if "py_exec" in kwargs and cmd.startswith(_UNQUOTED):
            cmd = "{py_exec:q} " + cmd[len(_UNQUOTED):]
        return original(self, cmd, **kwargs)

    _execute_cmd._quotes_interpreter = True
    cls._execute_cmd = _execute_cmd
