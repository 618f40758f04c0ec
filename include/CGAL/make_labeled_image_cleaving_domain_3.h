// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Builds a Labeled_image_cleaving_domain_3 from a CGAL::Image_3. Kept apart
// from <CGAL/Labeled_image_cleaving_domain_3.h> so that the core header does
// not pull in CGAL ImageIO.

#ifndef CGAL_MAKE_LABELED_IMAGE_CLEAVING_DOMAIN_3_H
#define CGAL_MAKE_LABELED_IMAGE_CLEAVING_DOMAIN_3_H

#include <CGAL/Image_3.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/Image_3_to_label_image.h>

namespace CGAL {

/// Domain of a scalar integer CGAL::Image_3: voxel (i,j,k) centred at
/// (i*vx + tx, j*vy + ty, k*vz + tz). Takes the named parameters of
/// Labeled_image_cleaving_domain_3 (`CGAL::parameters::indicators = ...`).
template <class K, class... NamedParameters>
Labeled_image_cleaving_domain_3<K> make_labeled_image_cleaving_domain_3(const CGAL::Image_3& image,
                                                                        const NamedParameters&... np) {
  return Labeled_image_cleaving_domain_3<K>(Lattice_cleaving_3::label_image_from_Image_3(image), np...);
}

}  // namespace CGAL

#endif  // CGAL_MAKE_LABELED_IMAGE_CLEAVING_DOMAIN_3_H
