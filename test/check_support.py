# Shared by the end-to-end check scripts (check_formats_meshio.py,
# check_vtk.py, check_gmsh.py, check_medit_meshio.py): a fresh work
# directory, failures collected with expect(), and the exit protocol of
# their CTest tests (print every failure and exit 1; 0 when none).
import os
import shutil
import sys


class Checks:
    def __init__(self, work=None):
        """`work`: a directory emptied (created) for the script's files."""
        self.work = work
        self.failures = []
        if work is not None:
            shutil.rmtree(work, ignore_errors=True)
            os.makedirs(work)

    def expect(self, what, got, want):
        if got != want:
            self.failures.append(f"{what}: got {got!r}, expected {want!r}")

    def path(self, name):
        return os.path.join(self.work, name)

    def exit_on_failures(self):
        """Prints the failures and exits 1 if there are any; returns otherwise."""
        if self.failures:
            print("FAIL:\n  " + "\n  ".join(self.failures))
            sys.exit(1)
