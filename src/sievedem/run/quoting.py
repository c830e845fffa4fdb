"""A workaround for Snakemake (9.x): a script rule runs as `{python} {script:q}`, the
interpreter's path unquoted, so in a folder whose path has a space every script job fails
(exit 127) while `snakemake -n` looks fine. Quoting the path where Snakemake uses the running
interpreter fixes it; a conda, container or module environment keeps Snakemake's own way."""

from __future__ import annotations


def quote_script_interpreter() -> bool:
    """Make Snakemake quote the interpreter's path of every script job; False (and nothing
    changed) if this Snakemake has no such method or it is already patched."""
    try:
        from snakemake.script import PythonScript
    except ImportError:
        return False
    original = getattr(PythonScript, "execute_script", None)
    if original is None or getattr(original, "quoted", False):
        return False

    def execute_script(self, fname, edit=False):
        if self.container_img is not None or self.conda_env is not None or self.env_modules:
            return original(self, fname, edit)
        import sys

        self._execute_cmd(
            "{py_exec:q} {fname:q}", py_exec=sys.executable, fname=fname, is_python_script=True
        )

    execute_script.quoted = True
    PythonScript.execute_script = execute_script
    return True
