"""What the plot scripts of tools/ share (plot-bounce.py, plot-rig.py, plot-fit.py)."""
import os
import sys

# Debian's python3-matplotlib (tools/install-deps.sh) belongs to the system interpreter; a
# pyenv or virtualenv python3 earlier on PATH does not see it, so a script retries there.
SYSTEM_PYTHON = "/usr/bin/python3"


def import_pyplot(argv):
    """matplotlib.pyplot with the Agg backend (files only, no display). Without matplotlib the
    script re-runs itself under the system interpreter (this call then does not return); when
    that one has none either, it prints why on stderr and returns None (the caller exits 2)."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        return plt
    except ImportError:
        if os.path.exists(SYSTEM_PYTHON) and os.path.realpath(sys.executable) != os.path.realpath(SYSTEM_PYTHON):
            os.execv(SYSTEM_PYTHON, [SYSTEM_PYTHON] + argv)
        name = os.path.basename(argv[0])
        print(f"{name}: matplotlib is missing (Debian: apt-get install python3-matplotlib)", file=sys.stderr)
        return None
