// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// MetaImage and VTK legacy readers, the physical-memory guard,
// CGAL::Indicator_volumes_cleaving_domain_3, strip_materials() and the
// VTU / Gmsh / TetGen / OFF-surface writers, ASCII and binary (.meshb,
// appended raw and zlib VTU, Gmsh 4.1 binary) byte by byte.

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_VTU.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/IO/write_gmsh.h>
#include <CGAL/IO/write_meshb.h>
#include <CGAL/IO/write_surfaces.h>
#include <CGAL/IO/write_tetgen.h>
#include <CGAL/Indicator_volumes_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/IO/write_mesh_files.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/Lattice_cleaving_3/reference_meshes.h>
#include <CGAL/Lattice_cleaving_3/strip_materials.h>
#include <CGAL/make_cleaved_mesh_3.h>
#include "test_support.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <sys/stat.h>
#include <unistd.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#ifndef LC3_SHARED_DATA_DIR
#define LC3_SHARED_DATA_DIR "../shared/data"
#endif

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Mesh = CGAL::Cleaved_mesh_3<K>;
using Indicator_domain = CGAL::Indicator_volumes_cleaving_domain_3<K>;
namespace LC = CGAL::Lattice_cleaving_3;

namespace {

using lc3_test::tmp;

bool exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

void spit(const std::string& p, const std::vector<unsigned char>& b) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}
void append(std::vector<unsigned char>& b, const std::string& s) { b.insert(b.end(), s.begin(), s.end()); }
std::vector<unsigned char> bytes_of(const std::string& s) {
  return std::vector<unsigned char>(s.begin(), s.end());
}

std::vector<unsigned char> zlib_compress(const std::vector<unsigned char>& in) {
  uLongf n = compressBound(uLong(in.size()));
  std::vector<unsigned char> out(n);
  compress2(out.data(), &n, in.data(), uLong(in.size()), 6);
  out.resize(n);
  return out;
}

using lc3_test::to_bytes;

const std::array<std::size_t, 3> dims{{5, 4, 3}};
// Values that use the type's range: negative for signed types, > 2^15 for 32-bit.
template <class T>
std::vector<T> volume() {
  std::vector<T> v;
  for (std::size_t k = 0; k < dims[2]; ++k)
    for (std::size_t j = 0; j < dims[1]; ++j)
      for (std::size_t i = 0; i < dims[0]; ++i) {
        long long x = (long long)((i * 7 + j * 3 + k * 11) % 13);
        if (std::is_signed<T>::value) x -= 6;
        if (sizeof(T) >= 4 && std::is_integral<T>::value)
          x *= 100003;
        else if (sizeof(T) == 2)
          x *= 1001;
        v.push_back(T(x));
      }
  return v;
}

std::string mha_header(const std::string& type, bool msb, bool compressed, const std::string& data_file,
                       const std::string& extra = "") {
  std::ostringstream s;
  s << "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = "
    << (msb ? "True" : "False") << "\nCompressedData = " << (compressed ? "True" : "False")
    << "\nTransformMatrix = 1 0 0 0 1 0 0 0 1\nOffset = 1.5 -2 3.25\nCenterOfRotation = 0 0 0\n"
       "AnatomicalOrientation = RAI\nElementSpacing = 0.5 2 1.25\nDimSize = "
    << dims[0] << " " << dims[1] << " " << dims[2] << "\n"
    << extra << "ElementType = " << type << "\nElementDataFile = " << data_file << "\n";
  return s.str();
}

template <class T>
void expect_volume(const LC::Label_image& img, const std::string& what) {
  const std::vector<T> v = volume<T>();
  ASSERT_EQ(img.dims, dims) << what;
  EXPECT_DOUBLE_EQ(img.spacing[0], 0.5) << what;
  EXPECT_DOUBLE_EQ(img.spacing[1], 2.0) << what;
  EXPECT_DOUBLE_EQ(img.spacing[2], 1.25) << what;
  EXPECT_DOUBLE_EQ(img.origin[0], 1.5) << what;
  EXPECT_DOUBLE_EQ(img.origin[1], -2.0) << what;
  EXPECT_DOUBLE_EQ(img.origin[2], 3.25) << what;
  ASSERT_EQ(img.labels.size(), v.size()) << what;
  for (std::size_t i = 0; i < v.size(); ++i)
    ASSERT_EQ(img.labels[i], std::int32_t(v[i])) << what << " voxel " << i;
}

template <class T>
void metaimage_roundtrip(const std::string& type) {
  const std::vector<T> v = volume<T>();
  for (int variant = 0; variant < 6; ++variant) {
    const bool msb = variant % 2 == 1;
    const bool compressed = variant >= 2 && variant < 4;
    const bool detached = variant >= 4;
    const std::vector<unsigned char> raw = to_bytes(v, msb);
    const std::vector<unsigned char> data = compressed ? zlib_compress(raw) : raw;
    const std::string name = tmp().file("mi_" + type + std::to_string(variant));
    std::string path;
    if (!detached) {
      std::vector<unsigned char> file = bytes_of(mha_header(type, msb, compressed, "LOCAL"));
      file.insert(file.end(), data.begin(), data.end());
      path = name + ".mha";
      spit(path, file);
    } else {
      // .mhd + .raw, and .mhd + .zraw with CompressedDataSize
      const bool z = variant == 5;
      const std::vector<unsigned char> payload = z ? zlib_compress(raw) : raw;
      const std::string extra = z ? "CompressedDataSize = " + std::to_string(payload.size()) + "\n" : "";
      spit(name + (z ? ".zraw" : ".raw"), payload);
      const std::string base = name.substr(name.find_last_of('/') + 1);
      spit(name + ".mhd", bytes_of(mha_header(type, msb, z, base + (z ? ".zraw" : ".raw"), extra)));
      path = name + ".mhd";
    }
    expect_volume<T>(LC::read_label_image(path), type + " variant " + std::to_string(variant));
  }
}

template <class T>
void vtk_roundtrip(const std::string& type) {
  const std::vector<T> v = volume<T>();
  for (int binary = 0; binary < 2; ++binary) {
    std::ostringstream h;
    h << "# vtk DataFile Version 3.0\nwritten by test_io_formats\n"
      << (binary ? "BINARY" : "ASCII") << "\nDATASET STRUCTURED_POINTS\nDIMENSIONS " << dims[0] << " "
      << dims[1] << " " << dims[2] << "\nSPACING 0.5 2 1.25\nORIGIN 1.5 -2 3.25\nPOINT_DATA " << v.size()
      << "\nSCALARS labels " << type << " 1\nLOOKUP_TABLE default\n";
    std::vector<unsigned char> file = bytes_of(h.str());
    if (binary) {
      const auto b = to_bytes(v, true);
      file.insert(file.end(), b.begin(), b.end());
    } else {
      std::ostringstream d;
      for (std::size_t i = 0; i < v.size(); ++i) d << (long long)v[i] << (i % 9 == 8 ? "\n" : " ");
      append(file, d.str());
    }
    const std::string path = tmp().file("vtk_" + type + std::to_string(binary) + ".vtk");
    spit(path, file);
    expect_volume<T>(LC::read_label_image(path), "vtk " + type + (binary ? " binary" : " ascii"));
  }
}

std::string error_of(const std::string& path) {
  try {
    LC::read_label_image(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

// ------------------------------------------------------------------ readers

TEST(ReadMetaImage, AllIntegerTypesByteOrdersCompressionAndDetachedData) {
  metaimage_roundtrip<std::uint8_t>("MET_UCHAR");
  metaimage_roundtrip<std::int8_t>("MET_CHAR");
  metaimage_roundtrip<std::uint16_t>("MET_USHORT");
  metaimage_roundtrip<std::int16_t>("MET_SHORT");
  metaimage_roundtrip<std::uint32_t>("MET_UINT");
  metaimage_roundtrip<std::int32_t>("MET_INT");
  metaimage_roundtrip<float>("MET_FLOAT");
  metaimage_roundtrip<double>("MET_DOUBLE");
}

TEST(ReadMetaImage, ScalarFieldsAndAsciiData) {
  // Non-integer floats: a scalar image, not a label image.
  std::vector<float> f;
  for (std::size_t i = 0; i < dims[0] * dims[1] * dims[2]; ++i) f.push_back(0.25f * float(i) - 3.f);
  std::vector<unsigned char> file = bytes_of(mha_header("MET_FLOAT", true, false, "LOCAL"));
  const auto b = to_bytes(f, true);
  file.insert(file.end(), b.begin(), b.end());
  spit(tmp().file("field.mha"), file);
  const LC::Scalar_image s = LC::read_scalar_image(tmp().file("field.mha"));
  ASSERT_EQ(s.values.size(), f.size());
  for (std::size_t i = 0; i < f.size(); ++i) EXPECT_EQ(s.values[i], f[i]);
  EXPECT_EQ(s.voxel_type, "float");
  EXPECT_NE(error_of(tmp().file("field.mha")).find("non-integer"), std::string::npos);

  // BinaryData = False: values as text after the header.
  std::string text = mha_header("MET_SHORT", false, false, "LOCAL");
  text.replace(text.find("BinaryData = True"), 17, "BinaryData = False");
  for (short x : volume<short>()) text += std::to_string(x) + " ";
  spit(tmp().file("ascii.mha"), bytes_of(text));
  expect_volume<short>(LC::read_label_image(tmp().file("ascii.mha")), "ascii mha");

  // HeaderSize = -1: the data are the last bytes of the .raw file.
  std::vector<unsigned char> raw(17, 0xAB);
  const auto vb = to_bytes(volume<std::uint8_t>(), false);
  raw.insert(raw.end(), vb.begin(), vb.end());
  spit(tmp().file("skip.raw"), raw);
  spit(tmp().file("skip.mhd"),
       bytes_of(mha_header("MET_UCHAR", false, false, "skip.raw", "HeaderSize = -1\n")));
  expect_volume<std::uint8_t>(LC::read_label_image(tmp().file("skip.mhd")), "HeaderSize -1");
}

TEST(ReadMetaImage, TransformMatrixWarning) {
  std::string h = mha_header("MET_UCHAR", false, false, "LOCAL");
  h.replace(h.find("TransformMatrix = 1 0 0 0 1 0 0 0 1"), 35, "TransformMatrix = 0 1 0 1 0 0 0 0 1");
  std::vector<unsigned char> file = bytes_of(h);
  const auto b = to_bytes(volume<std::uint8_t>(), false);
  file.insert(file.end(), b.begin(), b.end());
  spit(tmp().file("rot.mha"), file);
  const auto img = LC::read_label_image(tmp().file("rot.mha"));
  EXPECT_NE(img.warning.find("TransformMatrix"), std::string::npos) << img.warning;
}

TEST(ReadMetaImage, Errors) {
  const auto good = to_bytes(volume<std::uint16_t>(), false);
  auto mha = [&](const std::string& header, const std::vector<unsigned char>& data) {
    static int n = 0;
    const std::string p = tmp().file("bad" + std::to_string(n++) + ".mha");
    std::vector<unsigned char> f = bytes_of(header);
    f.insert(f.end(), data.begin(), data.end());
    spit(p, f);
    return error_of(p);
  };
  const std::string h = mha_header("MET_USHORT", false, false, "LOCAL");
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = h;
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    s.replace(at, from.size(), to);
    return s;
  };
  EXPECT_NE(mha(h, {good.begin(), good.begin() + 7}).find("truncated data: expected 120 bytes, got 7"),
            std::string::npos);
  EXPECT_NE(mha(with("MET_USHORT", "MET_LONG"), good).find("unsupported MetaImage ElementType 'MET_LONG'"),
            std::string::npos);
  EXPECT_NE(mha(with("NDims = 3", "NDims = 2"), good).find("bad dimension count"), std::string::npos);
  EXPECT_NE(mha(with("DimSize = 5 4 3", "DimSize = 5 4"), good).find("bad dimension count"),
            std::string::npos);
  EXPECT_NE(mha(with("DimSize = 5 4 3", "DimSize = 5 0 3"), good).find("zero image dimension"),
            std::string::npos);
  EXPECT_NE(mha(with("DimSize = 5 4 3", "DimSize = 5 x 3"), good).find("malformed MetaImage field DimSize"),
            std::string::npos);
  EXPECT_NE(
      mha(with("ElementSpacing = 0.5 2 1.25", "ElementSpacing = 0.5 0 1.25"), good).find("spacing is zero"),
      std::string::npos);
  EXPECT_NE(mha(with("ObjectType = Image", "ObjectType = Mesh"), good).find("ObjectType"), std::string::npos);
  EXPECT_NE(mha(with("ElementDataFile = LOCAL", "ElementDataFile = LIST"), good).find("multi-file"),
            std::string::npos);
  EXPECT_NE(mha(with("ElementDataFile = LOCAL", "ElementDataFile = nothere.raw"), good).find("no such file"),
            std::string::npos);
  EXPECT_NE(mha(with("ElementDataFile = LOCAL\n", ""), {}).find("no ElementDataFile"), std::string::npos);
  EXPECT_NE(mha(with("ElementDataFile = LOCAL\n", ""), good).find("malformed MetaImage header line"),
            std::string::npos);
  EXPECT_NE(mha(with("BinaryDataByteOrderMSB = False", "BinaryDataByteOrderMSB = maybe"), good)
                .find("expected True or False"),
            std::string::npos);
  EXPECT_NE(mha(with("DimSize = 5 4 3", "DimSize = 4000 4000 4000"), good).find("too large for memory"),
            std::string::npos);
  EXPECT_NE(
      mha(with("ElementType = MET_USHORT", "ElementNumberOfChannels = 3\nElementType = MET_USHORT"), good)
          .find("vector images"),
      std::string::npos);
  // Corrupt and truncated zlib data.
  const std::string hz = with("CompressedData = False", "CompressedData = True");
  auto z = zlib_compress(good);
  auto corrupt = z;
  for (std::size_t i = 2; i < corrupt.size() && i < 12; ++i) corrupt[i] ^= 0x5a;
  EXPECT_NE(mha(hz, corrupt).find("corrupt gzip data"), std::string::npos) << mha(hz, corrupt);
  EXPECT_NE(mha(hz, {z.begin(), z.begin() + long(z.size() / 2)}).find("truncated"), std::string::npos);
  // ASCII values out of the type's range.
  std::string ascii = with("BinaryData = True", "BinaryData = False");
  std::string values;
  for (int i = 0; i < 60; ++i) values += (i == 59 ? "70000 " : "1 ");
  EXPECT_NE(mha(ascii, bytes_of(values)).find("out of range for uint16"), std::string::npos);
  // A header claiming far more ASCII values than its data holds is refused
  // before anything that size is allocated (found by fuzz_read_nrrd).
  std::string huge = ascii;
  huge.replace(huge.find("DimSize = 5 4 3"), 15, "DimSize = 2000 2000 400");
  EXPECT_NE(mha(huge, bytes_of("1 2 3"))
                .find("truncated data: expected 1600000000 ASCII values, but the data has only 5 bytes"),
            std::string::npos);
}

TEST(ReadVTK, AllTypesAsciiAndBinary) {
  vtk_roundtrip<std::uint8_t>("unsigned_char");
  vtk_roundtrip<std::int8_t>("char");
  vtk_roundtrip<std::uint16_t>("unsigned_short");
  vtk_roundtrip<std::int16_t>("short");
  vtk_roundtrip<std::uint32_t>("unsigned_int");
  vtk_roundtrip<std::int32_t>("int");
  vtk_roundtrip<std::int32_t>("vtktypeint32");
  vtk_roundtrip<float>("float");
  vtk_roundtrip<double>("double");
}

TEST(ReadVTK, Errors) {
  auto vtk = [&](const std::string& text, const std::vector<unsigned char>& data = {}) {
    static int n = 0;
    const std::string p = tmp().file("bad" + std::to_string(n++) + ".vtk");
    std::vector<unsigned char> f = bytes_of(text);
    f.insert(f.end(), data.begin(), data.end());
    spit(p, f);
    return error_of(p);
  };
  const std::string head = "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET STRUCTURED_POINTS\n";
  const std::string body =
      "DIMENSIONS 5 4 3\nSPACING 1 1 1\nORIGIN 0 0 0\nPOINT_DATA 60\nSCALARS s unsigned_char 1\nLOOKUP_TABLE "
      "default\n";
  const auto data = to_bytes(volume<std::uint8_t>(), true);
  EXPECT_EQ(vtk(head + body, data), "(no error)");
  EXPECT_NE(
      vtk(head + body, {data.begin(), data.begin() + 10}).find("truncated data: expected 60 bytes, got 10"),
      std::string::npos);
  EXPECT_NE(
      vtk("# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n").find("only STRUCTURED_POINTS"),
      std::string::npos);
  EXPECT_NE(vtk("hello\n").find("not a VTK legacy file"), std::string::npos);
  EXPECT_NE(vtk("# vtk DataFile Version 3.0\nt\nXML\n").find("expected ASCII or BINARY"), std::string::npos);
  std::string b2 = body;
  b2.replace(b2.find("POINT_DATA 60"), 13, "POINT_DATA 61");
  EXPECT_NE(vtk(head + b2, data).find("POINT_DATA is 61 but DIMENSIONS 5 4 3 need 60"), std::string::npos);
  b2 = body;
  b2.replace(b2.find("unsigned_char 1"), 15, "unsigned_char 3");
  EXPECT_NE(vtk(head + b2, data).find("components"), std::string::npos);
  b2 = body;
  b2.replace(b2.find("unsigned_char"), 13, "bit");
  EXPECT_NE(vtk(head + b2, data).find("unsupported VTK scalar type 'bit'"), std::string::npos);
  EXPECT_NE(vtk(head + "DIMENSIONS 5 4 3\nCELL_DATA 24\n").find("CELL_DATA is not supported"),
            std::string::npos);
  EXPECT_NE(vtk(head + "DIMENSIONS 5 4\n").find("DIMENSIONS"), std::string::npos);
  EXPECT_NE(vtk(head + "DIMENSIONS 5 4 3\nSPACING 1 0 1\nPOINT_DATA 60\nSCALARS s char\n", data)
                .find("spacing is zero"),
            std::string::npos);
  EXPECT_NE(
      vtk(head + "DIMENSIONS 5 4 3\nPOINT_DATA 60\nCOLOR_SCALARS c 3\n").find("unsupported VTK attribute"),
      std::string::npos);
  EXPECT_NE(vtk(head + "DIMENSIONS 5 4 3\nPOINT_DATA 60\n").find("no SCALARS"), std::string::npos);
  EXPECT_NE(vtk(head + "DIMENSIONS 5 4 3\nFROBNICATE 2\n").find("unknown VTK keyword 'FROBNICATE'"),
            std::string::npos);
}

TEST(ReadImage, FormatSniffedWithoutExtension) {
  // MetaImage and VTK content under a neutral name.
  std::vector<unsigned char> mha = bytes_of(mha_header("MET_UCHAR", false, false, "LOCAL"));
  const auto b = to_bytes(volume<std::uint8_t>(), false);
  mha.insert(mha.end(), b.begin(), b.end());
  spit(tmp().file("noext_mha.img3d"), mha);
  expect_volume<std::uint8_t>(LC::read_label_image(tmp().file("noext_mha.img3d")), "sniffed mha");
  std::vector<unsigned char> vtk = bytes_of(
      "# vtk DataFile Version 2.0\nx\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 5 4 3\nSPACING 0.5 2 "
      "1.25\n"
      "ORIGIN 1.5 -2 3.25\nPOINT_DATA 60\nSCALARS s unsigned_char\nLOOKUP_TABLE default\n");
  vtk.insert(vtk.end(), b.begin(), b.end());
  spit(tmp().file("noext_vtk.img3d"), vtk);
  expect_volume<std::uint8_t>(LC::read_label_image(tmp().file("noext_vtk.img3d")), "sniffed vtk");
}

TEST(ReadImage, RefusesImagesLargerThanPhysicalMemory) {
  const double mem = LC::internal::image_io::physical_memory_bytes();
  ASSERT_GT(mem, 0.0);
  // The largest cube below LC3_MAX_IMAGE_VOXELS, of doubles: ~25.8 GB of
  // decoded data + labels. Nothing is allocated either way (the file is tiny).
  const std::size_t n = 1290;
  const double need = double(n) * n * n * 12;
  std::string h =
      "NRRD0004\ntype: double\ndimension: 3\nsizes: 1290 1290 1290\nendian: little\nencoding: raw\n\n";
  spit(tmp().file("huge.nrrd"), bytes_of(h + std::string(64, '\0')));
  const std::string e = error_of(tmp().file("huge.nrrd"));
  if (need > mem)
    EXPECT_NE(e.find("too large for memory: 1290x1290x1290 voxels of double need"), std::string::npos) << e;
  else
    EXPECT_NE(e.find("truncated"), std::string::npos) << e;
  // Decoded size close to the machine's memory: refused before allocating.
  const std::size_t side = std::size_t(std::cbrt(mem / 5.0)) + 2;  // uint8 + int32 per voxel
  if (double(side) * side * side <= double(std::size_t(LC3_MAX_IMAGE_VOXELS))) {
    const std::string s = std::to_string(side);
    spit(tmp().file("huge8.nrrd"), bytes_of("NRRD0004\ntype: uchar\ndimension: 3\nsizes: " + s + " " + s +
                                            " " + s + "\nencoding: raw\n\n"));
    EXPECT_NE(error_of(tmp().file("huge8.nrrd")).find("too large for memory"), std::string::npos);
  }
}

TEST(ReadNrrd, NegativeSpacingsWarnLikeOtherFlips) {
  // 2x2x2 uchar; a flipped axis in "spacings" is ignored like a flip in
  // "space directions": absolute value, and a warning.
  const std::string data("\0\1\0\1\0\1\0\1", 8);
  const std::string head = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n";
  spit(tmp().file("flip.nrrd"), bytes_of(head + "spacings: 0.5 -2 1\n\n" + data));
  const auto img = LC::read_label_image(tmp().file("flip.nrrd"));
  EXPECT_EQ(img.spacing, (std::array<double, 3>{{0.5, 2.0, 1.0}}));
  EXPECT_NE(img.warning.find("negative NRRD spacings"), std::string::npos) << img.warning;
  spit(tmp().file("plain.nrrd"), bytes_of(head + "spacings: 0.5 2 1\n\n" + data));
  EXPECT_EQ(LC::read_label_image(tmp().file("plain.nrrd")).warning, "");
}

// ------------------------------------------------------- indicator volumes

namespace {

LC::Scalar_image field(std::array<std::size_t, 3> d, std::array<double, 3> sp, std::array<double, 3> org,
                       float (*f)(std::size_t, std::size_t, std::size_t)) {
  LC::Scalar_image s;
  s.dims = d;
  s.spacing = sp;
  s.origin = org;
  for (std::size_t k = 0; k < d[2]; ++k)
    for (std::size_t j = 0; j < d[1]; ++j)
      for (std::size_t i = 0; i < d[0]; ++i) s.values.push_back(f(i, j, k));
  return s;
}

float linear_a(std::size_t i, std::size_t j, std::size_t k) {
  return float(i) + 2.f * float(j) - 0.5f * float(k);
}
float linear_b(std::size_t i, std::size_t j, std::size_t k) { return 3.f - float(i) + float(j * k % 3); }
float constant(std::size_t, std::size_t, std::size_t) { return 0.25f; }

}  // namespace

TEST(IndicatorVolumesDomain, TrilinearInterpolationGeometryAndLabels) {
  const std::array<std::size_t, 3> d{{6, 5, 4}};
  const std::array<double, 3> sp{{0.5, 2.0, 1.0}}, org{{-1.0, 3.0, 10.0}};
  std::vector<LC::Scalar_image> v = {field(d, sp, org, linear_a), field(d, sp, org, linear_b)};
  Indicator_domain dom(v, {"a.nrrd", "b.nrrd"});
  ASSERT_EQ(dom.number_of_materials(), 2);
  EXPECT_EQ(dom.material_label(0), 1);  // materials 1..n in the order given
  EXPECT_EQ(dom.material_label(1), 2);
  EXPECT_DOUBLE_EQ(dom.sampling_step(), 0.5);
  // Box = physical extent of the voxels.
  EXPECT_DOUBLE_EQ(dom.bbox().xmin(), -1.25);
  EXPECT_DOUBLE_EQ(dom.bbox().xmax(), -1.0 + 5.5 * 0.5);
  EXPECT_DOUBLE_EQ(dom.bbox().ymin(), 2.0);
  EXPECT_DOUBLE_EQ(dom.bbox().zmax(), 13.5);
  // linear_a is linear: trilinear interpolation reproduces it exactly inside.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(0, 5), uy(0, 4), uz(0, 3);
  for (int n = 0; n < 200; ++n) {
    const double i = ux(rng), j = uy(rng), k = uz(rng);
    const Point p(org[0] + i * sp[0], org[1] + j * sp[1], org[2] + k * sp[2]);
    EXPECT_NEAR(dom.indicator(0, p), i + 2 * j - 0.5 * k, 1e-12);
  }
  // Voxel centres give the voxel values; outside the centres the values clamp.
  EXPECT_DOUBLE_EQ(dom.indicator(1, dom.voxel_center(2, 3, 1)), double(linear_b(2, 3, 1)));
  EXPECT_DOUBLE_EQ(dom.indicator(0, Point(-100, 3.0 + 2 * 2, 10.0)), double(linear_a(0, 2, 0)));
  EXPECT_DOUBLE_EQ(dom.indicator(0, Point(100, 100, 100)), double(linear_a(5, 4, 3)));
  EXPECT_TRUE(std::isfinite(dom.indicator(0, Point(std::nan(""), 0, 0))));
  // A half-way point between two voxel centres along x.
  const Point mid(org[0] + 1.5 * sp[0], org[1] + 2 * sp[1], org[2] + 1 * sp[2]);
  EXPECT_DOUBLE_EQ(dom.indicator(1, mid), 0.5 * (double(linear_b(1, 2, 1)) + double(linear_b(2, 2, 1))));
  EXPECT_EQ(dom.value_range(0).first, linear_a(0, 0, 3));
  EXPECT_EQ(dom.value_range(0).second, linear_a(5, 4, 0));
  // Given labels.
  Indicator_domain labelled(v, {}, {10, 4});
  EXPECT_EQ(labelled.material_label(0), 10);
  EXPECT_EQ(labelled.material_label(1), 4);
}

TEST(IndicatorVolumesDomain, MaterialAtIsTheExactArgmaxWithTiesToTheSmallestIndex) {
  const std::array<std::size_t, 3> d{{7, 6, 5}};
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> q(0, 4);
  // Quantised random values: many exact ties.
  std::vector<LC::Scalar_image> v;
  for (int m = 0; m < 4; ++m) {
    LC::Scalar_image s;
    s.dims = d;
    s.spacing = {{1.0, 0.75, 1.5}};
    s.origin = {{0.0, 0.0, 0.0}};
    for (std::size_t i = 0; i < d[0] * d[1] * d[2]; ++i) s.values.push_back(0.25f * float(q(rng)));
    v.push_back(s);
  }
  Indicator_domain dom(v);
  std::uniform_real_distribution<double> u(-1.0, 8.0);
  std::uniform_int_distribution<int> grid(-2, 14);
  int ties = 0;
  const int mats[4] = {3, 1, 0, 2};
  for (int n = 0; n < 4000; ++n) {
    // Half random points, half on a half-voxel grid (exact ties).
    const Point p =
        n % 2 ? Point(u(rng), u(rng), u(rng)) : Point(0.5 * grid(rng), 0.375 * grid(rng), 0.75 * grid(rng));
    double f[4];
    for (int m = 0; m < 4; ++m) f[m] = dom.indicator(m, p);
    int best = 0;
    for (int m = 1; m < 4; ++m)
      if (f[m] > f[best]) best = m;
    for (int m = 0; m < 4; ++m)
      if (m != best && f[m] == f[best]) ++ties;
    ASSERT_EQ(dom.material_at(p), best) << n;
    double out[4];
    dom.indicators(p, mats, 4, out);
    for (int i = 0; i < 4; ++i) ASSERT_EQ(out[i], f[mats[i]]);  // bit-identical
  }
  EXPECT_GT(ties, 100);  // the tie rule was exercised
}

TEST(IndicatorVolumesDomain, RejectsBadVolumesNamingTheFile) {
  const std::array<std::size_t, 3> d{{4, 3, 2}};
  const std::array<double, 3> sp{{1, 1, 1}}, org{{0, 0, 0}};
  auto error = [](const std::vector<LC::Scalar_image>& v, std::vector<std::string> names) {
    try {
      Indicator_domain dom(v, names);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  LC::Scalar_image a = field(d, sp, org, constant), b = field(d, sp, org, linear_a);
  EXPECT_EQ(error({a, b}, {"a", "b"}), "(no error)");
  LC::Scalar_image nan = b;
  nan.values[1 + 4 * (2 + 3 * 1)] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(error({a, nan}, {"a.nrrd", "b.nrrd"}),
            "b.nrrd: voxel (1, 2, 1) has the value NaN: indicator volumes must be finite everywhere");
  LC::Scalar_image inf = b;
  inf.values[0] = -std::numeric_limits<float>::infinity();
  EXPECT_NE(error({inf, a}, {"x.nii", "y.nii"}).find("x.nii: voxel (0, 0, 0) has the value -Inf"),
            std::string::npos);
  LC::Scalar_image other = field({{4, 3, 3}}, sp, org, constant);
  EXPECT_EQ(
      error({a, other}, {"one.nrrd", "two.nrrd"}),
      "indicator volumes 'one.nrrd' (4x3x2 voxels) and 'two.nrrd' (4x3x3 voxels) differ in size: all volumes "
      "must have the same dims");
  LC::Scalar_image shifted = field(d, sp, {{0.5, 0, 0}}, constant);
  EXPECT_NE(error({a, shifted}, {"one.nrrd", "two.nrrd"}).find("different voxel grids"), std::string::npos);
  EXPECT_NE(error({}, {}).find("no indicator volume"), std::string::npos);
  // From files: the reader's errors name the file.
  try {
    Indicator_domain dom(std::vector<std::string>{tmp().file("missing1.nrrd"), tmp().file("missing2.nrrd")});
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing1.nrrd"), std::string::npos);
  }
}

TEST(IndicatorVolumesDomain, CleaverSpheresFromSharedData) {
  const std::string dir = LC3_SHARED_DATA_DIR;
  std::vector<std::string> files;
  for (int i = 1; i <= 4; ++i) files.push_back(dir + "/cleaver_spheres_ind" + std::to_string(i) + ".nrrd");
  if (!exists(files[0])) GTEST_SKIP() << "shared data not found at " << dir;
  Indicator_domain dom(files);
  ASSERT_EQ(dom.number_of_materials(), 4);
  // A braced list of C strings (as in doc/io_formats.md) selects the file-name constructor.
  Indicator_domain braced({files[0].c_str(), files[1].c_str()});
  EXPECT_EQ(braced.number_of_materials(), 2);
  // Argmax voxel counts of the manifest: 7463, 2924, 5714, 5851.
  std::vector<std::size_t> counts(4, 0);
  for (std::size_t k = 0; k < 28; ++k)
    for (std::size_t j = 0; j < 28; ++j)
      for (std::size_t i = 0; i < 28; ++i) ++counts[std::size_t(dom.material_at(dom.voxel_center(i, j, k)))];
  EXPECT_EQ(counts, (std::vector<std::size_t>{7463, 2924, 5714, 5851}));
  CGAL::Cleaving_criteria_3<K> criteria(CGAL::parameters::cell_size = 1.5);
  const Mesh mesh = CGAL::make_cleaved_mesh_3(dom, criteria);
  const auto report = LC::check_mesh(mesh);
  EXPECT_TRUE(report.valid());
  EXPECT_TRUE(report.triangles_valid());
  std::set<int> mats(mesh.materials.begin(), mesh.materials.end());
  EXPECT_EQ(mats, (std::set<int>{1, 2, 3, 4}));
}

// ---------------------------------------------------------------- strip

namespace {

// A real cleaved mesh of three nested materials from indicator volumes.
const Mesh& nested_mesh() {
  static const Mesh mesh = [] {
    const std::array<std::size_t, 3> d{{12, 12, 12}};
    std::vector<LC::Scalar_image> v(3);
    for (int m = 0; m < 3; ++m) {
      v[std::size_t(m)].dims = d;
      for (std::size_t k = 0; k < 12; ++k)
        for (std::size_t j = 0; j < 12; ++j)
          for (std::size_t i = 0; i < 12; ++i) {
            const double r = std::sqrt((i - 5.5) * (i - 5.5) + (j - 5.5) * (j - 5.5) + (k - 6.0) * (k - 6.0));
            const double f = m == 0 ? r - 4.5 : m == 1 ? std::min(4.5 - r, r - 2.5) : 2.5 - r;
            v[std::size_t(m)].values.push_back(float(f));
          }
    }
    Indicator_domain dom(v);
    return CGAL::make_cleaved_mesh_3(dom, CGAL::Cleaving_criteria_3<K>(CGAL::parameters::cell_size = 1.0));
  }();
  return mesh;
}

double signed_volume(const Point& a, const Point& b, const Point& c, const Point& d) {
  return CGAL::to_double(CGAL::volume(a, b, c, d));
}

}  // namespace

TEST(StripMaterials, DropsTetsAndVerticesAndTurnsInterfacesIntoBoundary) {
  const Mesh& mesh = nested_mesh();
  const auto full = LC::check_mesh(mesh);
  ASSERT_TRUE(full.valid());
  ASSERT_TRUE(full.triangles_valid());
  ASSERT_EQ(full.materials.size(), 3u);

  // Strip the outer material 1: a ball (materials 2, 3) whose boundary is off the box.
  const Mesh ball = LC::strip_materials(mesh, {1});
  std::set<int> mats(ball.materials.begin(), ball.materials.end());
  EXPECT_EQ(mats, (std::set<int>{2, 3}));
  EXPECT_EQ(ball.tetrahedra.size(), full.materials.at(2).tetrahedra + full.materials.at(3).tetrahedra);
  // No unreferenced vertex, fewer vertices, indices in range.
  std::vector<char> used(ball.points.size(), 0);
  for (const auto& t : ball.tetrahedra)
    for (auto v : t) {
      ASSERT_LT(v, ball.points.size());
      used[v] = 1;
    }
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
  EXPECT_LT(ball.points.size(), mesh.points.size());

  // The plain checker sees open faces (off the box) ...
  const auto plain = LC::check_mesh(ball);
  EXPECT_GT(plain.open_faces, 0u);
  EXPECT_FALSE(plain.valid());
  // ... which the boundary triangles close: valid, with exact triangles.
  LC::Mesh_check_options o;
  o.boundary_triangles_close_faces = true;
  const auto r = LC::check_mesh(ball, o);
  EXPECT_TRUE(r.valid()) << (r.messages.empty() ? "" : r.messages[0]);
  EXPECT_TRUE(r.triangles_valid()) << (r.messages.empty() ? "" : r.messages[0]);
  EXPECT_EQ(r.open_faces, 0u);
  EXPECT_EQ(r.boundary_faces, plain.open_faces);
  EXPECT_NEAR(r.materials.at(2).volume, full.materials.at(2).volume, 1e-9);
  // The former interface 1|2 triangles are now boundary triangles {2, -1}.
  std::size_t former = 0, boundary = 0;
  for (const auto& ab : mesh.triangle_materials)
    if ((ab[0] == 1 && ab[1] == 2) || (ab[0] == 2 && ab[1] == 1)) ++former;
  for (const auto& ab : ball.triangle_materials) {
    EXPECT_NE(ab[0], 1);
    EXPECT_NE(ab[1], 1);
    if (ab[0] == 2 && ab[1] == -1) ++boundary;
    EXPECT_NE(ab[0], -1);  // boundary triangles face outward: {material, -1}
  }
  EXPECT_EQ(boundary, former);

  // Without a triangle, an open face is still an error (cracks are found).
  Mesh cracked = ball;
  cracked.triangles.pop_back();
  cracked.triangle_materials.pop_back();
  const auto rc = LC::check_mesh(cracked, o);
  EXPECT_EQ(rc.open_faces, 1u);
  EXPECT_FALSE(rc.valid());

  // Stripping the inner material leaves a shell; all: empty; unknown labels ignored.
  const Mesh shell = LC::strip_materials(mesh, {3, 99});
  const auto rs = LC::check_mesh(shell, o);
  EXPECT_TRUE(rs.valid());
  EXPECT_TRUE(rs.triangles_valid());
  EXPECT_TRUE(LC::strip_materials(mesh, {1, 2, 3}).empty());
  EXPECT_EQ(LC::strip_materials(mesh, {}).tetrahedra, mesh.tetrahedra);
}

// ---------------------------------------------------------------- writers

TEST(Writers, VtuGmshTetgenContent) {
  Mesh mesh = LC::make_kuhn_box_mesh<K>(2, CGAL::Bbox_3(0, 0, 0, 1, 1, 1), 4, 9);
  std::ostringstream vtu, msh, node, ele;
  ASSERT_TRUE(CGAL::IO::write_VTU(vtu, mesh));
  ASSERT_TRUE(CGAL::IO::write_GMSH(msh, mesh));
  ASSERT_TRUE(CGAL::IO::write_TETGEN(node, ele, mesh));
  const std::size_t nv = mesh.points.size(), nt = mesh.tetrahedra.size(), ntri = mesh.triangles.size();
  EXPECT_NE(
      vtu.str().find("NumberOfPoints=\"" + std::to_string(nv) + "\" NumberOfCells=\"" + std::to_string(nt)),
      std::string::npos);
  EXPECT_NE(vtu.str().find("<DataArray type=\"Int32\" Name=\"material\" format=\"ascii\">"),
            std::string::npos);

  // Gmsh: sections, physical names, entity and element counts.
  std::istringstream in(msh.str());
  std::string line;
  std::map<std::string, std::string> after;  // first line after each $Section
  std::vector<std::string> names;
  std::string section;
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '$') {
      section = line;
      after[section] = "";
      continue;
    }
    if (after[section].empty())
      after[section] = line;
    else if (section == "$PhysicalNames")
      names.push_back(line);
  }
  EXPECT_EQ(after["$MeshFormat"], "4.1 0 8");
  EXPECT_EQ(after["$PhysicalNames"], "5");  // 2 materials + {-1,4} {-1,9} {4,9}
  EXPECT_EQ(names, (std::vector<std::string>{"3 1 \"material_4\"", "3 2 \"material_9\"", "2 3 \"boundary_4\"",
                                             "2 4 \"boundary_9\"", "2 5 \"interface_4_9\""}));
  EXPECT_EQ(after["$Entities"], "0 0 3 2");
  EXPECT_EQ(after["$Nodes"], "1 " + std::to_string(nv) + " 1 " + std::to_string(nv));
  EXPECT_EQ(after["$Elements"], "5 " + std::to_string(nt + ntri) + " 1 " + std::to_string(nt + ntri));

  // TetGen.
  std::istringstream nn(node.str()), ee(ele.str());
  std::getline(nn, line);
  EXPECT_EQ(line, std::to_string(nv) + " 3 0 0");
  std::getline(ee, line);
  EXPECT_EQ(line, std::to_string(nt) + " 4 1");
  std::size_t idx;
  std::uint32_t v[4];
  int region;
  for (std::size_t t = 0; t < nt; ++t) {
    ASSERT_TRUE(ee >> idx >> v[0] >> v[1] >> v[2] >> v[3] >> region);
    EXPECT_EQ(idx, t);
    for (int c = 0; c < 4; ++c) EXPECT_EQ(v[c], mesh.tetrahedra[t][std::size_t(c)]);
    EXPECT_EQ(region, mesh.materials[t]);
  }
  // Inconsistent arrays: nothing written, false.
  Mesh bad = mesh;
  bad.materials.pop_back();
  std::ostringstream none;
  EXPECT_FALSE(CGAL::IO::write_VTU(none, bad));
  EXPECT_FALSE(CGAL::IO::write_GMSH(none, bad));
  EXPECT_FALSE(CGAL::IO::write_TETGEN_ele(none, bad));
  EXPECT_TRUE(none.str().empty());
}

// ---------------------------------------------------------------- binary writers

namespace {

/// Reads native-endian numbers (the writers write the host's byte order)
/// and text lines from a byte string.
struct Byte_reader {
  const std::string& s;
  std::size_t at = 0;
  template <class T>
  T get() {
    T v{};
    if (at + sizeof(T) > s.size()) {
      ADD_FAILURE() << "read past the end at " << at;
      at = s.size();
      return v;
    }
    std::memcpy(&v, s.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  std::string line() {
    const std::size_t end = std::min(s.find('\n', at), s.size());
    std::string l = s.substr(at, end - at);
    at = std::min(end + 1, s.size());
    return l;
  }
  bool starts(const std::string& text) const { return s.compare(at, text.size(), text) == 0; }
};

template <class T>
std::string bytes_of(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

/// The bytes of the appended DataArray `name` of a binary VTU file,
/// decompressed if the file says vtkZLibDataCompressor; also its type.
std::string vtu_appended_array(const std::string& file, const std::string& name, std::string* type) {
  const std::size_t tag = file.find("Name=\"" + name + "\"");
  if (tag == std::string::npos) {
    ADD_FAILURE() << "no DataArray " << name;
    return {};
  }
  const std::size_t element = file.rfind("<DataArray", tag);
  const std::size_t t = file.find("type=\"", element) + 6;
  *type = file.substr(t, file.find('"', t) - t);
  const std::size_t o = file.find("offset=\"", tag) + 8;
  const std::uint64_t offset = std::stoull(file.substr(o, file.find('"', o) - o));
  const std::size_t data = file.find('_', file.find("<AppendedData encoding=\"raw\">")) + 1;
  const bool zlib = file.find("compressor=\"vtkZLibDataCompressor\"") < data;
  Byte_reader r{file, std::size_t(data + offset)};
  if (!zlib) {
    const std::uint64_t n = r.get<std::uint64_t>();
    return file.substr(r.at, n);
  }
  const std::uint64_t blocks = r.get<std::uint64_t>(), block_size = r.get<std::uint64_t>();
  const std::uint64_t last = r.get<std::uint64_t>();
  std::vector<std::uint64_t> sizes;
  for (std::uint64_t b = 0; b < blocks; ++b) sizes.push_back(r.get<std::uint64_t>());
  std::string out;
  for (std::uint64_t b = 0; b < blocks; ++b) {
    std::string block(b + 1 == blocks && last != 0 ? last : block_size, '\0');
    uLongf n = uLongf(block.size());
    EXPECT_EQ(uncompress(reinterpret_cast<Bytef*>(&block[0]), &n,
                         reinterpret_cast<const Bytef*>(file.data() + r.at), uLong(sizes[b])),
              Z_OK);
    EXPECT_EQ(n, block.size());
    out += block;
    r.at += sizes[b];
  }
  return out;
}

}  // namespace

TEST(BinaryWriters, MeshbFollowsTheGmfLayoutInVersions2And3) {
  const Mesh mesh = nested_mesh();
  const auto patches = LC::internal::medit_patches(mesh.triangle_materials);
  for (int version : {2, 3}) {
    SCOPED_TRACE("version " + std::to_string(version));
    std::ostringstream os;
    ASSERT_TRUE(CGAL::IO::write_MESHB(os, mesh, version));
    const std::string s = os.str();
    Byte_reader r{s};
    EXPECT_EQ(r.get<std::int32_t>(), 1);
    EXPECT_EQ(r.get<std::int32_t>(), version);
    // Each keyword: code, then the offset of the next keyword.
    auto keyword = [&](std::int32_t code) {
      EXPECT_EQ(r.get<std::int32_t>(), code);
      return version >= 3 ? r.get<std::int64_t>() : std::int64_t(r.get<std::int32_t>());
    };
    std::int64_t next = keyword(3);
    EXPECT_EQ(r.get<std::int32_t>(), 3);
    EXPECT_EQ(std::size_t(next), r.at);
    next = keyword(4);
    ASSERT_EQ(r.get<std::int32_t>(), std::int32_t(mesh.points.size()));
    for (const auto& p : mesh.points) {
      EXPECT_EQ(r.get<double>(), p.x());
      EXPECT_EQ(r.get<double>(), p.y());
      EXPECT_EQ(r.get<double>(), p.z());
      EXPECT_EQ(r.get<std::int32_t>(), 0);
    }
    EXPECT_EQ(std::size_t(next), r.at);
    next = keyword(8);
    ASSERT_EQ(r.get<std::int32_t>(), std::int32_t(mesh.tetrahedra.size()));
    for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
      for (auto v : mesh.tetrahedra[t]) EXPECT_EQ(r.get<std::int32_t>(), std::int32_t(v + 1));
      EXPECT_EQ(r.get<std::int32_t>(), mesh.materials[t]);
    }
    EXPECT_EQ(std::size_t(next), r.at);
    next = keyword(6);
    ASSERT_EQ(r.get<std::int32_t>(), std::int32_t(mesh.triangles.size()));
    std::set<std::int32_t> refs;
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      for (auto v : mesh.triangles[i]) EXPECT_EQ(r.get<std::int32_t>(), std::int32_t(v + 1));
      const std::int32_t ref = r.get<std::int32_t>();
      ASSERT_GE(ref, 1);
      ASSERT_LE(std::size_t(ref), patches.size());
      const auto& ab = mesh.triangle_materials[i];
      EXPECT_EQ(patches[std::size_t(ref - 1)],
                (std::array<std::int32_t, 2>{std::min(ab[0], ab[1]), std::max(ab[0], ab[1])}));
      refs.insert(ref);
    }
    EXPECT_EQ(refs.size(), patches.size());
    EXPECT_EQ(std::size_t(next), r.at);
    EXPECT_EQ(keyword(54), 0);
    EXPECT_EQ(r.at, s.size());
  }
  // The triangle refs are the ASCII file's.
  std::ostringstream ascii;
  ASSERT_TRUE(CGAL::IO::write_MEDIT(ascii, mesh));
  EXPECT_NE(ascii.str().find("# patch " + std::to_string(patches.size()) + " = materials"),
            std::string::npos);

  std::ostringstream none;
  EXPECT_FALSE(CGAL::IO::write_MESHB(none, mesh, 1));  // float32 coordinates: refused
  EXPECT_FALSE(CGAL::IO::write_MESHB(none, mesh, 4));
  Mesh bad = mesh;
  bad.triangle_materials.pop_back();
  EXPECT_FALSE(CGAL::IO::write_MESHB(none, bad));
  EXPECT_TRUE(none.str().empty());
}

TEST(BinaryWriters, MeshbReadsBackIntoTheSameMesh) {
  const Mesh& mesh = nested_mesh();
  std::ostringstream ascii;
  ASSERT_TRUE(CGAL::IO::write_MEDIT(ascii, mesh));
  Mesh from_ascii;
  std::istringstream ai(ascii.str());
  ASSERT_TRUE(CGAL::IO::read_MEDIT(ai, from_ascii));
  for (int version : {2, 3}) {
    std::ostringstream os;
    ASSERT_TRUE(CGAL::IO::write_MESHB(os, mesh, version));
    std::istringstream is(os.str());
    Mesh back;
    std::string error;
    ASSERT_TRUE(CGAL::IO::read_MEDIT(is, back, &error)) << error;
    EXPECT_EQ(back.points, mesh.points) << version;  // bit-exact
    EXPECT_EQ(back.tetrahedra, mesh.tetrahedra);
    EXPECT_EQ(back.materials, mesh.materials);
    EXPECT_EQ(back.triangles, from_ascii.triangles);
    EXPECT_EQ(back.triangle_materials, from_ascii.triangle_materials);
  }
}

namespace {

// A hand-made .meshb in either byte order, keyword by keyword.
struct Meshb_builder {
  int version;
  bool swap;
  std::string s;
  template <class T>
  void put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (swap) std::reverse(b, b + sizeof(T));
    s.append(b, sizeof(T));
  }
  void integer(std::int64_t v) {
    if (version == 4)
      put(std::int64_t(v));
    else
      put(std::int32_t(v));
  }
  // Keyword header; the offset of the next keyword is patched by end().
  std::size_t keyword(std::int32_t code) {
    put(code);
    const std::size_t at = s.size();
    if (version >= 3)
      put(std::int64_t(0));
    else
      put(std::int32_t(0));
    return at;
  }
  void end(std::size_t header) {
    Meshb_builder p{version, swap, {}};
    if (version >= 3)
      p.put(std::int64_t(s.size()));
    else
      p.put(std::int32_t(s.size()));
    s.replace(header, p.s.size(), p.s);
  }
};

std::string hand_made_meshb(int version, bool swap, bool hexahedra = false) {
  Meshb_builder b{version, swap, {}};
  b.put(std::int32_t(1));
  b.put(std::int32_t(version));
  std::size_t k = b.keyword(3);
  b.put(std::int32_t(3));
  b.end(k);
  k = b.keyword(13);  // Corners: skipped
  b.integer(1);
  b.integer(2);
  b.end(k);
  k = b.keyword(4);
  b.integer(4);
  const double p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (const auto& q : p) {
    for (double c : q) {
      if (version == 1)
        b.put(float(c));
      else
        b.put(c);
    }
    b.integer(0);
  }
  b.end(k);
  k = b.keyword(hexahedra ? 10 : 8);
  b.integer(1);
  for (int v : {1, 2, 3, 4}) b.integer(v);
  b.integer(7);
  b.end(k);
  k = b.keyword(6);
  b.integer(1);
  for (int v : {1, 3, 2}) b.integer(v);
  b.integer(1);
  b.end(k);
  b.keyword(54);
  return b.s;
}

}  // namespace

TEST(BinaryWriters, MeshbReaderVersionsByteOrdersAndErrors) {
  for (int version : {1, 2, 3, 4})
    for (bool swap : {false, true}) {
      SCOPED_TRACE("version " + std::to_string(version) + (swap ? ", swapped" : ""));
      std::istringstream is(hand_made_meshb(version, swap));
      Mesh m;
      std::string error;
      ASSERT_TRUE(CGAL::IO::read_MEDIT(is, m, &error)) << error;
      ASSERT_EQ(m.points.size(), 4u);
      EXPECT_EQ(m.points[1], Point(1, 0, 0));
      EXPECT_EQ(m.tetrahedra, (std::vector<Mesh::Tetrahedron>{{0, 1, 2, 3}}));
      EXPECT_EQ(m.materials, (std::vector<std::int32_t>{7}));
      ASSERT_EQ(m.triangles.size(), 1u);
      EXPECT_EQ(m.triangle_materials[0], (Mesh::Material_pair{7, -1}));  // normal out of the tetrahedron
    }
  auto error_of = [](const std::string& data) {
    std::istringstream is(data);
    Mesh m;
    std::string error;
    EXPECT_FALSE(CGAL::IO::read_MEDIT(is, m, &error));
    EXPECT_TRUE(m.points.empty());
    return error;
  };
  const std::string good = hand_made_meshb(3, false);
  EXPECT_NE(error_of(good.substr(0, good.size() - 40)).find("medit binary: truncated"), std::string::npos);
  EXPECT_NE(error_of(hand_made_meshb(2, true, true)).find("unsupported element section 'Hexahedra'"),
            std::string::npos);
  std::string bad_version = good;
  bad_version[4] = 9;
  EXPECT_NE(error_of(bad_version).find("unsupported .meshb version 9"), std::string::npos);
  std::string bad_index = good;
  // The first tetrahedron vertex index (1) set to 0.
  const std::size_t tet = bad_index.find(std::string("\x08\0\0\0", 4));
  ASSERT_NE(tet, std::string::npos);
  bad_index[tet + 4 + 8 + 4] = 0;
  EXPECT_NE(error_of(bad_index).find("tetrahedron 1: vertex index 0 out of range"), std::string::npos);
}

TEST(BinaryWriters, VtuAppendedRawAndZlibHoldTheMeshArrays) {
  const Mesh mesh = nested_mesh();
  std::vector<double> points;
  for (const auto& p : mesh.points) points.insert(points.end(), {p.x(), p.y(), p.z()});
  std::vector<std::int32_t> connectivity, offsets;
  for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
    for (auto v : mesh.tetrahedra[t]) connectivity.push_back(std::int32_t(v));
    offsets.push_back(std::int32_t(4 * (t + 1)));
  }
  const std::vector<std::uint8_t> types(mesh.tetrahedra.size(), 10);
  std::string ascii_header;
  for (auto encoding :
       {CGAL::IO::VTU_encoding::raw, CGAL::IO::VTU_encoding::zlib, CGAL::IO::VTU_encoding::zlib_fast}) {
    const bool zlib = encoding != CGAL::IO::VTU_encoding::raw;
    SCOPED_TRACE(encoding == CGAL::IO::VTU_encoding::raw    ? "raw"
                 : encoding == CGAL::IO::VTU_encoding::zlib ? "zlib"
                                                            : "zlib_fast");
    std::ostringstream os;
    // Level 9 and a block size below the array sizes are exercised through
    // the compressor test below; here the default (level 1, 1 MiB blocks).
    ASSERT_TRUE(CGAL::IO::write_VTU(os, mesh, encoding));
    const std::string f = os.str();
    EXPECT_NE(f.find(LC::IO::internal::host_is_little_endian() ? "byte_order=\"LittleEndian\""
                                                               : "byte_order=\"BigEndian\""),
              std::string::npos);
    EXPECT_EQ(f.find("compressor=\"vtkZLibDataCompressor\"") != std::string::npos, zlib);
    EXPECT_NE(f.find("NumberOfPoints=\"" + std::to_string(mesh.points.size()) + "\" NumberOfCells=\"" +
                     std::to_string(mesh.tetrahedra.size()) + "\""),
              std::string::npos);
    const std::string tail = "\n  </AppendedData>\n</VTKFile>\n";
    EXPECT_EQ(f.substr(f.size() - tail.size()), tail);
    std::string type;
    EXPECT_EQ(vtu_appended_array(f, "Points", &type), bytes_of(points));
    EXPECT_EQ(type, "Float64");
    EXPECT_EQ(vtu_appended_array(f, "connectivity", &type), bytes_of(connectivity));
    EXPECT_EQ(type, "Int32");
    EXPECT_EQ(vtu_appended_array(f, "offsets", &type), bytes_of(offsets));
    EXPECT_EQ(vtu_appended_array(f, "types", &type), bytes_of(types));
    EXPECT_EQ(type, "UInt8");
    EXPECT_EQ(vtu_appended_array(f, "material", &type), bytes_of(mesh.materials));
    EXPECT_EQ(type, "Int32");
    if (encoding == CGAL::IO::VTU_encoding::zlib_fast) {
      // The largest compressed array (Points) comes last, for any number of
      // threads (with threads it is compressed while the others are
      // written): the same bytes on 1 and 3 threads (issue #14).
      std::ostringstream threaded;
      ASSERT_TRUE(CGAL::IO::write_VTU(threaded, mesh, encoding, 1, 3));
      const std::string g = threaded.str();
      EXPECT_EQ(g, f);
      for (const char* name : {"Points", "connectivity", "offsets", "types", "material"})
        EXPECT_EQ(vtu_appended_array(g, name, &type), vtu_appended_array(f, name, &type)) << name;
      const std::size_t points_offset = g.find("offset=\"", g.find("Name=\"Points\""));
      const std::size_t material_offset = g.find("offset=\"", g.find("Name=\"material\""));
      EXPECT_GT(std::stoull(g.substr(points_offset + 8)), std::stoull(g.substr(material_offset + 8)));
    }
  }
  // Interface triangles: compact vertices, the pairs, the patch ids.
  const auto patches = LC::internal::medit_patches(mesh.triangle_materials);
  std::size_t interface_vertices = 0;
  for (auto encoding : {CGAL::IO::VTU_encoding::zlib, CGAL::IO::VTU_encoding::zlib_fast}) {
    SCOPED_TRACE(encoding == CGAL::IO::VTU_encoding::zlib ? "interfaces, zlib" : "interfaces, zlib_fast");
    std::ostringstream os;
    ASSERT_TRUE(CGAL::IO::write_VTU_interfaces(os, mesh, encoding, 1,
                                               encoding == CGAL::IO::VTU_encoding::zlib_fast ? 2u : 1u));
    const std::string f = os.str();
    std::string type;
    const std::string vertex = vtu_appended_array(f, "vertex", &type);
    const std::string conn = vtu_appended_array(f, "connectivity", &type);
    const std::string pairs = vtu_appended_array(f, "materials", &type);
    const std::string ids = vtu_appended_array(f, "interface", &type);
    ASSERT_EQ(conn.size(), 12 * mesh.triangles.size());
    ASSERT_EQ(pairs.size(), 8 * mesh.triangles.size());
    ASSERT_EQ(ids.size(), 4 * mesh.triangles.size());
    std::vector<std::int32_t> V(vertex.size() / 4), C(mesh.triangles.size() * 3),
        P(2 * mesh.triangles.size()), I(mesh.triangles.size());
    std::memcpy(V.data(), vertex.data(), vertex.size());
    std::memcpy(C.data(), conn.data(), conn.size());
    std::memcpy(P.data(), pairs.data(), pairs.size());
    std::memcpy(I.data(), ids.data(), ids.size());
    EXPECT_TRUE(std::is_sorted(V.begin(), V.end()));
    interface_vertices = vertex.size() / 4;
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(std::uint32_t(V[std::size_t(C[3 * i + std::size_t(k)])]),
                  mesh.triangles[i][std::size_t(k)]);
      EXPECT_EQ(P[2 * i], mesh.triangle_materials[i][0]);
      EXPECT_EQ(P[2 * i + 1], mesh.triangle_materials[i][1]);
      const auto& ab = mesh.triangle_materials[i];
      EXPECT_EQ(patches[std::size_t(I[i] - 1)],
                (std::array<std::int32_t, 2>{std::min(ab[0], ab[1]), std::max(ab[0], ab[1])}));
    }
    EXPECT_NE(f.find("<CellData Scalars=\"interface\">"), std::string::npos);
    EXPECT_NE(f.find("<PointData>"), std::string::npos);
  }
  // ASCII interfaces: the same counts, inline.
  std::ostringstream text;
  ASSERT_TRUE(CGAL::IO::write_VTU_interfaces(text, mesh));
  EXPECT_NE(text.str().find("NumberOfPoints=\"" + std::to_string(interface_vertices) + "\" NumberOfCells=\"" +
                            std::to_string(mesh.triangles.size()) + "\""),
            std::string::npos);
  EXPECT_EQ(text.str().find("AppendedData"), std::string::npos);
}

TEST(BinaryWriters, ZlibBlocksFollowVtkZLibDataCompressor) {
  // 2.5 blocks of 1000 bytes: three blocks, the last one of 500 bytes; a
  // value straddling a block boundary (8-byte doubles, 1000 = 125 * 8, so
  // a 4-byte int first shifts them).
  LC::IO::internal::Zlib_block_compressor z(9, 1000);
  std::string expected;
  const std::int32_t first = 7;
  z.put(first);
  expected.append(reinterpret_cast<const char*>(&first), 4);
  for (int i = 0; i < 312; ++i) {
    const double d = i * 0.5;
    z.put(d);
    expected.append(reinterpret_cast<const char*>(&d), 8);
  }
  ASSERT_EQ(expected.size(), 2500u);
  const auto out = z.finish();
  const std::string s(out.begin(), out.end());
  Byte_reader r{s};
  EXPECT_EQ(r.get<std::uint64_t>(), 3u);
  EXPECT_EQ(r.get<std::uint64_t>(), 1000u);
  EXPECT_EQ(r.get<std::uint64_t>(), 500u);
  std::uint64_t sizes[3] = {r.get<std::uint64_t>(), r.get<std::uint64_t>(), r.get<std::uint64_t>()};
  std::string back;
  for (int b = 0; b < 3; ++b) {
    std::string block(b == 2 ? 500 : 1000, '\0');
    uLongf n = uLongf(block.size());
    ASSERT_EQ(uncompress(reinterpret_cast<Bytef*>(&block[0]), &n,
                         reinterpret_cast<const Bytef*>(s.data() + r.at), uLong(sizes[b])),
              Z_OK);
    back += block;
    r.at += sizes[b];
  }
  EXPECT_EQ(r.at, s.size());
  EXPECT_EQ(back, expected);
  // Threads compress batches of blocks in parallel: the same bytes.
  for (unsigned threads : {2u, 3u, 8u}) {
    LC::IO::internal::Zlib_block_compressor zt(9, 1000, threads);
    zt.bytes(expected.data(), expected.size());
    EXPECT_EQ(zt.finish(), out) << threads << " threads";
  }
  // Empty array: no block.
  LC::IO::internal::Zlib_block_compressor e;
  EXPECT_EQ(e.finish().size(), 24u);
}

TEST(BinaryWriters, StoredZlibBlocksInflateToTheData) {
  // Arrays around the sizes that matter: empty, one byte, one stored piece
  // (65535), two, one full block (100000), blocks with a partial last one.
  for (std::size_t bytes : {std::size_t(0), std::size_t(1), std::size_t(65535), std::size_t(65536),
                            std::size_t(100000), std::size_t(250001)}) {
    SCOPED_TRACE(std::to_string(bytes) + " bytes");
    std::string data(bytes, '\0');
    for (std::size_t i = 0; i < bytes; ++i) data[i] = char((i * 7919) >> 3);
    std::ostringstream os;
    {
      LC::IO::internal::Binary_writer w(os);
      LC::IO::internal::Stored_zlib_block_writer z(w, bytes, 100000);
      // A 4-byte value first, so that later values straddle the blocks.
      std::size_t at = 0;
      if (bytes >= 4) {
        std::int32_t v;
        std::memcpy(&v, data.data(), 4);
        z.put(v);
        at = 4;
      }
      for (; at + 8 <= bytes; at += 8) {
        double d;
        std::memcpy(&d, data.data() + at, 8);
        z.put(d);
      }
      z.bytes(data.data() + at, bytes - at);
      z.finish();
    }
    const std::string s = os.str();
    EXPECT_EQ(s.size(), LC::IO::internal::Stored_zlib_block_writer::encoded_size(bytes, 100000));
    Byte_reader r{s};
    const std::uint64_t blocks = r.get<std::uint64_t>();
    EXPECT_EQ(blocks, (bytes + 99999) / 100000);
    EXPECT_EQ(r.get<std::uint64_t>(), 100000u);
    EXPECT_EQ(r.get<std::uint64_t>(), bytes % 100000);
    std::vector<std::uint64_t> sizes;
    for (std::uint64_t b = 0; b < blocks; ++b) sizes.push_back(r.get<std::uint64_t>());
    std::string back;
    for (std::uint64_t b = 0; b < blocks; ++b) {
      std::string block(b + 1 < blocks || bytes % 100000 == 0 ? 100000 : bytes % 100000, '\0');
      uLongf n = uLongf(block.size());
      ASSERT_EQ(uncompress(reinterpret_cast<Bytef*>(&block[0]), &n,
                           reinterpret_cast<const Bytef*>(s.data() + r.at), uLong(sizes[b])),
                Z_OK);
      EXPECT_EQ(n, block.size());
      back += block;
      r.at += sizes[b];
    }
    EXPECT_EQ(r.at, s.size());
    EXPECT_EQ(back, data);
  }
  // Fewer bytes than announced: an error, not a silently short array.
  std::ostringstream os;
  LC::IO::internal::Binary_writer w(os);
  LC::IO::internal::Stored_zlib_block_writer z(w, 16);
  z.put(std::int32_t(1));
  EXPECT_THROW(z.finish(), std::logic_error);
}

TEST(BinaryWriters, GmshBinaryHasTheAsciiFilesContent) {
  const Mesh mesh = nested_mesh();
  std::ostringstream text_os, bin_os;
  ASSERT_TRUE(CGAL::IO::write_GMSH(text_os, mesh));
  ASSERT_TRUE(CGAL::IO::write_GMSH_binary(bin_os, mesh));
  const std::string text = text_os.str(), bin = bin_os.str();
  Byte_reader r{bin};
  EXPECT_EQ(r.line(), "$MeshFormat");
  EXPECT_EQ(r.line(), "4.1 1 8");
  EXPECT_EQ(r.get<std::int32_t>(), 1);
  EXPECT_EQ(r.line(), "");
  EXPECT_EQ(r.line(), "$EndMeshFormat");
  // $Comments and $PhysicalNames: the ASCII file's text.
  const std::size_t names_begin = text.find("$Comments"), names_end = text.find("$Entities");
  EXPECT_EQ(bin.substr(r.at, names_end - names_begin), text.substr(names_begin, names_end - names_begin));
  r.at += names_end - names_begin;
  EXPECT_EQ(r.line(), "$Entities");
  // The ASCII file, token by token, drives the binary reading.
  std::istringstream t(text.substr(text.find("$Entities")));
  std::string word;
  t >> word;
  auto text_size = [&] {
    std::uint64_t v;
    t >> v;
    return v;
  };
  auto text_int = [&] {
    std::int64_t v;
    t >> v;
    return v;
  };
  auto text_real = [&] {
    double v;
    t >> v;
    return v;
  };
  std::uint64_t counts[4];
  for (auto& c : counts) {
    c = text_size();
    EXPECT_EQ(r.get<std::uint64_t>(), c);
  }
  for (std::uint64_t e = 0; e < counts[2] + counts[3]; ++e) {
    EXPECT_EQ(r.get<std::int32_t>(), text_int());  // tag
    for (int c = 0; c < 6; ++c) EXPECT_DOUBLE_EQ(r.get<double>(), text_real());
    const std::uint64_t nphys = text_size();
    EXPECT_EQ(r.get<std::uint64_t>(), nphys);
    for (std::uint64_t k = 0; k < nphys; ++k) EXPECT_EQ(r.get<std::int32_t>(), text_int());
    EXPECT_EQ(r.get<std::uint64_t>(), text_size());  // no bounding entities
  }
  EXPECT_EQ(r.line(), "");
  EXPECT_EQ(r.line(), "$EndEntities");
  t >> word;
  EXPECT_EQ(word, "$EndEntities");
  t >> word;
  EXPECT_EQ(r.line(), "$Nodes");
  std::uint64_t header[4];
  for (auto& h : header) {
    h = text_size();
    EXPECT_EQ(r.get<std::uint64_t>(), h);
  }
  EXPECT_EQ(header[1], mesh.points.size());
  for (int k = 0; k < 3; ++k) EXPECT_EQ(r.get<std::int32_t>(), text_int());
  const std::uint64_t nv = text_size();
  EXPECT_EQ(r.get<std::uint64_t>(), nv);
  for (std::uint64_t i = 0; i < nv; ++i) EXPECT_EQ(r.get<std::uint64_t>(), text_size());
  for (std::uint64_t i = 0; i < nv; ++i) {
    const auto& p = mesh.points[i];
    for (double c : {p.x(), p.y(), p.z()}) {
      EXPECT_EQ(r.get<double>(), c);  // bit-exact
      EXPECT_EQ(text_real(), c);      // 17 digits
    }
  }
  EXPECT_EQ(r.line(), "");
  EXPECT_EQ(r.line(), "$EndNodes");
  t >> word >> word;
  EXPECT_EQ(r.line(), "$Elements");
  for (auto& h : header) {
    h = text_size();
    EXPECT_EQ(r.get<std::uint64_t>(), h);
  }
  EXPECT_EQ(header[1], mesh.tetrahedra.size() + mesh.triangles.size());
  for (std::uint64_t b = 0; b < header[0]; ++b) {
    for (int k = 0; k < 2; ++k) EXPECT_EQ(r.get<std::int32_t>(), text_int());
    const std::int64_t type = text_int();
    EXPECT_EQ(r.get<std::int32_t>(), type);
    const std::uint64_t n = text_size();
    EXPECT_EQ(r.get<std::uint64_t>(), n);
    for (std::uint64_t e = 0; e < n * (type == 4 ? 5 : 4); ++e)
      EXPECT_EQ(r.get<std::uint64_t>(), text_size());
  }
  EXPECT_EQ(r.line(), "");
  EXPECT_EQ(r.line(), "$EndElements");
  EXPECT_EQ(r.at, bin.size());
  t >> word;
  EXPECT_EQ(word, "$EndElements");
}

TEST(BinaryWriters, OutputFilesByExtension) {
  using LC::IO::Mesh_file_format;
  EXPECT_EQ(LC::IO::mesh_file_format("a/b.MESHB"), Mesh_file_format::medit_binary);
  EXPECT_EQ(LC::IO::mesh_file_format("b.mesh"), Mesh_file_format::medit);
  EXPECT_EQ(LC::IO::mesh_file_format("b.Vtm"), Mesh_file_format::vtm);
  EXPECT_EQ(LC::IO::mesh_file_format("b.vtk"), Mesh_file_format::unknown);
  EXPECT_EQ(LC::IO::mesh_output_files("d/head.vtm"),
            (std::vector<std::string>{"d/head_tetrahedra.vtu", "d/head_interfaces.vtu", "d/head.vtm"}));
  EXPECT_EQ(LC::IO::mesh_output_files("d.x/head.ele"),
            (std::vector<std::string>{"d.x/head.node", "d.x/head.ele"}));
  // Written through the caller's function, in that order; the .vtm names
  // its blocks relative to itself.
  const Mesh mesh = nested_mesh();
  std::vector<std::string> order;
  std::string vtm;
  LC::IO::Mesh_output_options ascii;
  ascii.ascii = true;
  const auto files =
      LC::IO::write_mesh_files("some/dir/head.vtm", mesh, ascii,
                               [&](const std::string& file, const std::function<bool(std::ostream&)>& w) {
                                 std::ostringstream os;
                                 EXPECT_TRUE(w(os));
                                 order.push_back(file);
                                 if (file == "some/dir/head.vtm")
                                   vtm = os.str();
                                 else
                                   EXPECT_NE(os.str().find("format=\"ascii\""), std::string::npos);
                               });
  EXPECT_EQ(order, files);
  EXPECT_NE(vtm.find("<DataSet index=\"0\" name=\"tetrahedra\" file=\"head_tetrahedra.vtu\"/>"),
            std::string::npos);
  EXPECT_NE(vtm.find("<DataSet index=\"1\" name=\"interfaces\" file=\"head_interfaces.vtu\"/>"),
            std::string::npos);
  EXPECT_THROW(LC::IO::write_mesh_files("x.stl", mesh), std::invalid_argument);
}

TEST(Writers, InterfaceSurfacesAreOrientedAndEncloseTheMaterialVolumes) {
  const Mesh mesh = LC::strip_materials(nested_mesh(), {});
  const std::string dir = tmp().file("surfaces/sub");
  const auto files = CGAL::IO::write_interface_surfaces(dir, mesh);
  const auto pairs = CGAL::IO::interface_material_pairs(mesh);
  ASSERT_EQ(files.size(), pairs.size());
  EXPECT_EQ(CGAL::IO::interface_surface_file_name(3, 2), "surface_2_3.off");
  EXPECT_EQ(CGAL::IO::interface_surface_file_name(-1, 5), "surface_5_outside.off");
  // Enclosed volume by the divergence theorem: each material's surfaces,
  // with the stated orientation (normal from the smaller label into the
  // larger; out of the material on the boundary), give its volume.
  const auto report = LC::check_mesh(mesh);
  std::map<int, double> volume;
  std::size_t total = 0;
  for (std::size_t s = 0; s < pairs.size(); ++s) {
    std::ifstream in(files[s]);
    std::string off;
    std::size_t nv, nf, ne;
    ASSERT_TRUE(in >> off >> nv >> nf >> ne);
    EXPECT_EQ(off, "OFF");
    std::vector<Point> P;
    for (std::size_t i = 0; i < nv; ++i) {
      double x, y, z;
      in >> x >> y >> z;
      P.emplace_back(x, y, z);
    }
    double vol = 0;
    for (std::size_t f = 0; f < nf; ++f) {
      int three;
      std::size_t a, b, c;
      ASSERT_TRUE(in >> three >> a >> b >> c);
      ASSERT_LT(std::max({a, b, c}), nv);
      vol += signed_volume(Point(0, 0, 0), P[a], P[b], P[c]);
    }
    total += nf;
    const int lo = pairs[s][0], hi = pairs[s][1];
    if (lo == -1) {
      volume[hi] += vol;
    } else {
      volume[lo] += vol;
      volume[hi] -= vol;
    }
  }
  EXPECT_EQ(total, mesh.triangles.size());
  for (const auto& m : report.materials)
    EXPECT_NEAR(volume[m.first], m.second.volume, 1e-9 * report.box_volume) << "material " << m.first;
  // A file in the way of the directory: clear error.
  std::ofstream(tmp().file("plainfile")) << "x";
  EXPECT_THROW(CGAL::IO::write_interface_surfaces(tmp().file("plainfile"), mesh), std::runtime_error);
}
