"""Running the thicket program: where it is, one call, and a call that must succeed."""
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.realpath(__file__))))


def default_binary():
    """$THICKET if set, else the build of this checkout (build/engine/thicket)."""
    return os.environ.get("THICKET") or os.path.join(ROOT, "build", "engine", "thicket")


def call(binary, *args, **kwargs):
    """thicket ARGS, its output captured as text: the CompletedProcess."""
    return subprocess.run([binary, *map(str, args)], capture_output=True, text=True, **kwargs)


def require(binary, *args, what=None, **kwargs):
    """thicket ARGS that must succeed: the CompletedProcess, or the script stops with the command's exit status
    and the end of its error output."""
    r = call(binary, *args, **kwargs)
    if r.returncode != 0:
        sys.exit(f"error: {what or 'thicket ' + ' '.join(map(str, args))} failed (exit {r.returncode}): "
                 f"{r.stderr.strip()[-400:]}")
    return r
