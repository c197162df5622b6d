"""What the ctest drivers of the fetire commands share (check_bounce.py, check_rig.py,
check_massless.py, check_fit.py): one line per check, the failures collected for the exit
status, and whether the plot scripts can run."""
import os
import subprocess

failures = []


def check(condition, what):
    """Prints 'ok' or 'FAIL' and what was checked; a failure is kept for the exit status."""
    print(("ok    " if condition else "FAIL  ") + what, flush=True)
    if not condition:
        failures.append(what)
    return condition


def has_matplotlib():
    """As the plot scripts in tools/ find it: python3 on PATH, else the system interpreter."""
    for python in ("python3", "/usr/bin/python3"):
        try:
            if subprocess.run([python, "-c", "import matplotlib"], capture_output=True).returncode == 0:
                return True
        except OSError:
            pass
    return False


def check_pngs(directory, names, process):
    """Each of `names` in `directory` is a PNG file where matplotlib is installed; where it is
    not, the command's stderr (`process`, a CompletedProcess) warns that there are no plots."""
    if has_matplotlib():
        for png in names:
            path = os.path.join(directory, png)
            ok = os.path.isfile(path)
            if ok:
                with open(path, "rb") as f:
                    ok = f.read(8) == b"\x89PNG\r\n\x1a\n"
            check(ok, f"{png} is written (a PNG file)")
    else:
        check("warning: no plot" in process.stderr, "without matplotlib: a warning that there are no plots")
