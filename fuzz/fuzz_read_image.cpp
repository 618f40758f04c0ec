// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// libFuzzer target for one image reader of
// <CGAL/Lattice_cleaving_3/IO/read_label_image.h>, chosen at compile time
// with -DLC3_FUZZ_FORMAT=<n> (1 NRRD, 2 NIfTI-1, 3 INR, 4 MetaImage, 5 VTK).
// The input is the file content. A reader may only return a volume whose
// byte count matches its header, or throw std::runtime_error; anything else
// (crash, sanitizer report, other exception, leak) is a finding.

#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#ifndef LC3_FUZZ_FORMAT
#error "define LC3_FUZZ_FORMAT"
#endif

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace CGAL::Lattice_cleaving_3::internal::image_io;
  const std::vector<unsigned char> file(data, data + size);
  try {
#if LC3_FUZZ_FORMAT == 1
    Raw_volume v = read_nrrd("fuzz.nrrd", file);
#elif LC3_FUZZ_FORMAT == 2
    Raw_volume v = read_nifti("fuzz.nii", file);
#elif LC3_FUZZ_FORMAT == 3
    Raw_volume v = read_inr("fuzz.inr", file);
#elif LC3_FUZZ_FORMAT == 4
    Raw_volume v = read_metaimage("fuzz.mha", file);
#else
    Raw_volume v = read_vtk_legacy("fuzz.vtk", file);
#endif
    const std::size_t n = v.dims[0] * v.dims[1] * v.dims[2];
    if (n == 0 || v.bytes.size() != n * voxel_bytes(v.type)) std::abort();
    for (int a = 0; a < 3; ++a)
      if (!(v.spacing[std::size_t(a)] > 0.0)) std::abort();
    // Every voxel value is readable (and the conversion loop of the label reader runs).
    double sum = 0;
    for (std::size_t i = 0; i < n; ++i) sum += value_at(v, i);
    (void)sum;
  } catch (const std::runtime_error&) {
    // a clear error: fine
  }
  return 0;
}
