// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Package version. The top-level CMakeLists.txt reads it from here, so this
// is the only place to change it.

#ifndef CGAL_LATTICE_CLEAVING_3_VERSION_H
#define CGAL_LATTICE_CLEAVING_3_VERSION_H

#define LC3_VERSION_MAJOR 0
#define LC3_VERSION_MINOR 1
#define LC3_VERSION_PATCH 0
#define LC3_VERSION_STRING "0.1.0"

#endif  // CGAL_LATTICE_CLEAVING_3_VERSION_H
