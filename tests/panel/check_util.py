"""What every panel test script shares: its command line (MIMIC WORKDIR), a fresh work folder,
named checks that print ok/FAIL and are counted, and the exit status from that count."""
import os
import shutil
import sys

failures = []


def setup(argv):
    """(mimic, work) from `script MIMIC WORKDIR`; WORKDIR is emptied."""
    if len(argv) < 3:
        sys.exit(f"usage: {os.path.basename(argv[0])} MIMIC WORKDIR")
    mimic, work = argv[1], argv[2]
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    return mimic, work


def check(what, cond, detail=""):
    print(("ok   " if cond else "FAIL ") + what + ("" if cond else ": " + str(detail)))
    if not cond:
        failures.append(what)


def finish():
    """Prints the count the C++ driver looks for and exits non-zero on any failure."""
    print("failures:", len(failures))
    sys.exit(1 if failures else 0)
