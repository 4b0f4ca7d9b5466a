"""Run ldemfem command lines side by side, for the examples' scripts."""
import os
import subprocess
import sys
import time


def run_all(commands, jobs):
    """Run every command (a list of arguments), `jobs` at a time, one OpenMP
    thread each; exit with the failing command line if one fails. Returns the
    wall time [s]."""
    start = time.time()
    env = dict(os.environ, OMP_NUM_THREADS="1")
    pending, active = list(commands), []
    while pending or active:
        while pending and len(active) < jobs:
            command = pending.pop(0)
            active.append((command, subprocess.Popen(command, env=env)))
        time.sleep(0.2)
        for command, process in list(active):
            if process.poll() is not None:
                if process.returncode != 0:
                    sys.exit(f"run failed: {' '.join(command)}")
                active.remove((command, process))
    return time.time() - start
