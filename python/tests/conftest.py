# Copyright (c) 2026 Lattice Cleaving 3 contributors.
# SPDX-License-Identifier: MIT
"""Imports lattice_cleaving from the build tree (CTest sets
LC3_PYTHON_BUILD_DIR; by hand: LC3_PYTHON_BUILD_DIR=build/python)."""
import os
import sys
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("LC3_SOURCE_DIR", Path(__file__).resolve().parents[2]))
BUILD_PYTHON = Path(os.environ.get("LC3_PYTHON_BUILD_DIR", SOURCE_DIR / "build" / "python"))
sys.path.insert(0, str(BUILD_PYTHON))
CLEAVE3 = os.environ.get("LC3_CLEAVE3", str(BUILD_PYTHON.parent / "bin" / "cleave3"))
MICKEY = SOURCE_DIR / "test" / "data" / "cleaver_mickey.nrrd"


@pytest.fixture(scope="session")
def cleave3():
    if not os.access(CLEAVE3, os.X_OK):
        pytest.fail(f"cleave3 not found at {CLEAVE3} (set LC3_CLEAVE3)")
    return CLEAVE3
