// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Label image readers (NRRD, NIfTI-1, INR), CGAL::Image_3 conversion and
// CGAL::Labeled_image_cleaving_domain_3.

#include "test_support.h"
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/make_labeled_image_cleaving_domain_3.h>

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#ifndef LC3_SHARED_DATA_DIR
#define LC3_SHARED_DATA_DIR "../shared/data"
#endif
#ifndef LC3_TEST_DATA_DIR
#define LC3_TEST_DATA_DIR "test/data"
#endif

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Domain = CGAL::Labeled_image_cleaving_domain_3<K>;
using Indicators = CGAL::Lattice_cleaving_3::Label_indicators;
namespace kw = CGAL::parameters;

// Every indicator construction; the loops of the property tests run over it.
const Indicators all_indicators[] = {Indicators::faithful, Indicators::bspline1, Indicators::bspline2,
                                     Indicators::bspline3};
const char* name_of(Indicators i) { return CGAL::Lattice_cleaving_3::to_string(i); }
using CGAL::Lattice_cleaving_3::Label_image;
using CGAL::Lattice_cleaving_3::read_label_image;
using CGAL::Lattice_cleaving_3::read_scalar_image;
using CGAL::Lattice_cleaving_3::Scalar_image;

namespace {

const std::string shared_dir = LC3_SHARED_DATA_DIR;
const std::string test_dir = LC3_TEST_DATA_DIR;

bool exists(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0;
}

std::map<int, std::size_t> histogram(const std::vector<std::int32_t>& labels) {
  std::map<int, std::size_t> h;
  if (labels.empty()) return h;
  const auto mm = std::minmax_element(labels.begin(), labels.end());
  std::vector<std::size_t> dense(std::size_t(*mm.second - *mm.first + 1), 0);
  for (std::int32_t l : labels) ++dense[std::size_t(l - *mm.first)];
  for (std::size_t i = 0; i < dense.size(); ++i)
    if (dense[i]) h[int(i) + *mm.first] = dense[i];
  return h;
}

using lc3_test::tmp;

std::vector<unsigned char> slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<unsigned char>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void spit(const std::string& p, const std::vector<unsigned char>& b) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
}
void append(std::vector<unsigned char>& b, const std::string& s) { b.insert(b.end(), s.begin(), s.end()); }

std::vector<unsigned char> gzip(const std::vector<unsigned char>& in) {
  z_stream zs;
  std::memset(&zs, 0, sizeof(zs));
  deflateInit2(&zs, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
  std::vector<unsigned char> out(deflateBound(&zs, uLong(in.size())) + 64);
  zs.next_in = const_cast<Bytef*>(in.data());
  zs.avail_in = uInt(in.size());
  zs.next_out = out.data();
  zs.avail_out = uInt(out.size());
  deflate(&zs, Z_FINISH);
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

using lc3_test::to_bytes;

// A small test volume with a few labels; values via f(i,j,k).
std::array<std::size_t, 3> small_dims{{7, 5, 4}};
int small_label(std::size_t i, std::size_t j, std::size_t k) { return int((i * 3 + j * 5 + k * 7) % 11) - 2; }
template <class T>
std::vector<T> small_volume() {
  std::vector<T> v;
  for (std::size_t k = 0; k < small_dims[2]; ++k)
    for (std::size_t j = 0; j < small_dims[1]; ++j)
      for (std::size_t i = 0; i < small_dims[0]; ++i) v.push_back(T(small_label(i, j, k) + (std::is_unsigned<T>::value ? 2 : 0)));
  return v;
}

std::string nrrd_header(const std::string& type, const std::string& encoding, const std::string& endian,
                        const std::string& extra = "") {
  std::ostringstream s;
  s << "NRRD0004\n# a comment\ntype: " << type << "\ndimension: 3\nspace: left-posterior-superior\nsizes: "
    << small_dims[0] << " " << small_dims[1] << " " << small_dims[2]
    << "\nspace directions: (0.5,0,0) (0,2,0) (0,0,1.25)\nkinds: domain domain domain\nendian: " << endian
    << "\nencoding: " << encoding << "\nspace origin: (1,-2,3.5)\n" << extra;
  return s.str();
}

// NIfTI-1 single-file image.
std::vector<unsigned char> nifti_bytes(short datatype, short bitpix, const std::vector<unsigned char>& data_le,
                                       bool big_endian, float slope = 0.f, float inter = 0.f,
                                       std::array<short, 8> dim = {{3, 7, 5, 4, 1, 1, 1, 1}}) {
  std::vector<unsigned char> h(352, 0);
  auto put = [&](std::size_t off, const void* v, std::size_t n) {
    std::memcpy(h.data() + off, v, n);
    if (big_endian) std::reverse(h.begin() + long(off), h.begin() + long(off + n));
  };
  const std::int32_t sz = 348;
  put(0, &sz, 4);
  for (int a = 0; a < 8; ++a) put(40 + 2 * std::size_t(a), &dim[std::size_t(a)], 2);
  put(70, &datatype, 2);
  put(72, &bitpix, 2);
  const float pix[8] = {1.f, 0.5f, 2.f, 1.25f, 1.f, 1.f, 1.f, 1.f};
  for (int a = 0; a < 8; ++a) put(76 + 4 * std::size_t(a), &pix[a], 4);
  const float off = 352.f;
  put(108, &off, 4);
  put(112, &slope, 4);
  put(116, &inter, 4);
  const short qc = 1, sc = 1;
  put(252, &qc, 2);
  put(254, &sc, 2);
  const float srow[12] = {0.5f, 0, 0, 1.f, 0, 2.f, 0, -2.f, 0, 0, 1.25f, 3.5f};
  for (int a = 0; a < 12; ++a) put(280 + 4 * std::size_t(a), &srow[a], 4);
  std::memcpy(h.data() + 344, "n+1\0", 4);
  std::vector<unsigned char> d = data_le;
  if (big_endian && bitpix > 8)
    for (std::size_t i = 0; i < d.size(); i += std::size_t(bitpix / 8))
      std::reverse(d.begin() + long(i), d.begin() + long(i + std::size_t(bitpix / 8)));
  h.insert(h.end(), d.begin(), d.end());
  return h;
}

std::vector<unsigned char> inr_bytes(const std::string& type, int bits, const std::string& cpu,
                                     const std::vector<unsigned char>& data) {
  std::ostringstream s;
  s << "#INRIMAGE-4#{\nXDIM=" << small_dims[0] << "\nYDIM=" << small_dims[1] << "\nZDIM=" << small_dims[2]
    << "\nVDIM=1\nTYPE=" << type << "\nPIXSIZE=" << bits << " bits\nSCALE=2**0\nCPU=" << cpu
    << "\nVX=0.5\nVY=2\nVZ=1.25\n";
  std::string hdr = s.str();
  hdr.resize(252, '\n');
  hdr += "##}\n";
  std::vector<unsigned char> b(hdr.begin(), hdr.end());
  b.insert(b.end(), data.begin(), data.end());
  return b;
}

void expect_small_geometry(const Label_image& im, bool with_origin = true) {
  EXPECT_EQ(im.dims, small_dims);
  EXPECT_DOUBLE_EQ(im.spacing[0], 0.5);
  EXPECT_DOUBLE_EQ(im.spacing[1], 2.0);
  EXPECT_DOUBLE_EQ(im.spacing[2], 1.25);
  if (with_origin) {
    EXPECT_DOUBLE_EQ(im.origin[0], 1.0);
    EXPECT_DOUBLE_EQ(im.origin[1], -2.0);
    EXPECT_DOUBLE_EQ(im.origin[2], 3.5);
  }
}

void expect_small_labels(const Label_image& im, int shift) {
  ASSERT_EQ(im.labels.size(), small_dims[0] * small_dims[1] * small_dims[2]);
  for (std::size_t k = 0; k < small_dims[2]; ++k)
    for (std::size_t j = 0; j < small_dims[1]; ++j)
      for (std::size_t i = 0; i < small_dims[0]; ++i) ASSERT_EQ(im(i, j, k), small_label(i, j, k) + shift);
}

std::string error_of(const std::string& path) {
  try {
    read_label_image(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& sub) { return s.find(sub) != std::string::npos; }

// MANIFEST.md: per volume, dims, spacing and voxel counts.
struct Manifest_entry {
  std::string name;
  std::array<std::size_t, 3> dims{};
  std::array<double, 3> spacing{};
  std::size_t distinct = 0;
  std::map<int, std::size_t> counts;
};
std::vector<Manifest_entry> read_manifest() {
  std::vector<Manifest_entry> r;
  std::ifstream in(shared_dir + "/MANIFEST.md");
  std::string line;
  const std::regex geo(R"(dims \[(\d+), (\d+), (\d+)\], spacing \[([0-9.]+), ([0-9.]+), ([0-9.]+)\])");
  const std::regex cnt(R"(distinct labels: (\d+); voxel counts: (.*))");
  while (std::getline(in, line)) {
    std::smatch m;
    if (line.compare(0, 4, "### ") == 0) {
      r.emplace_back();
      r.back().name = line.substr(4);
    } else if (!r.empty() && std::regex_search(line, m, geo)) {
      for (int a = 0; a < 3; ++a) {
        r.back().dims[std::size_t(a)] = std::stoul(m[1 + a]);
        r.back().spacing[std::size_t(a)] = std::stod(m[4 + a]);
      }
    } else if (!r.empty() && std::regex_search(line, m, cnt)) {
      r.back().distinct = std::stoul(m[1]);
      std::istringstream s(m[2].str());
      std::string item;
      while (std::getline(s, item, ',')) {
        const auto c = item.find(':');
        r.back().counts[std::stoi(item.substr(0, c))] = std::stoul(item.substr(c + 1));
      }
    }
  }
  r.erase(std::remove_if(r.begin(), r.end(), [](const Manifest_entry& e) { return e.counts.empty(); }), r.end());
  return r;
}

}  // namespace

// =================================================================== readers

TEST(ReadLabelImage, BundledMickey) {
  const Label_image im = read_label_image(test_dir + "/cleaver_mickey.nrrd");
  EXPECT_EQ(im.dims, (std::array<std::size_t, 3>{{63, 63, 63}}));
  EXPECT_EQ(im.spacing, (std::array<double, 3>{{1.0, 1.0, 1.0}}));
  EXPECT_EQ(im.origin, (std::array<double, 3>{{0.0, 0.0, 0.0}}));
  EXPECT_EQ(im.voxel_type, "uint8");
  EXPECT_TRUE(im.warning.empty()) << im.warning;
  const auto h = histogram(im.labels);
  const std::map<int, std::size_t> expected{{1, 232028}, {2, 16348}, {3, 822}, {4, 822}, {5, 27}};
  EXPECT_EQ(h, expected);
}

TEST(ReadLabelImage, BundledTotalsegAbdomenSmall) {
  const Label_image im = read_label_image(test_dir + "/totalseg_abdomen_small.nrrd");
  EXPECT_EQ(im.dims, (std::array<std::size_t, 3>{{122, 101, 30}}));
  EXPECT_EQ(im.spacing, (std::array<double, 3>{{3.0, 3.0, 3.0}}));
  const auto h = histogram(im.labels);
  EXPECT_EQ(h.size(), 42u);
  EXPECT_EQ(h.at(13), 1u);
  EXPECT_EQ(h.at(0), 259435u);
  EXPECT_EQ(h.at(5), 38634u);
  EXPECT_EQ(h.at(117), 2100u);
  EXPECT_EQ(h.at(33), 70u);
}

TEST(ReadLabelImage, SharedDataMatchesManifest) {
  if (!exists(shared_dir + "/MANIFEST.md")) GTEST_SKIP() << "shared data folder " << shared_dir << " absent";
  const auto entries = read_manifest();
  ASSERT_EQ(entries.size(), 10u);
  for (const auto& e : entries) {
    SCOPED_TRACE(e.name);
    const Label_image a = read_label_image(shared_dir + "/" + e.name + ".nrrd");
    const Label_image b = read_label_image(shared_dir + "/" + e.name + ".nii.gz");
    for (const Label_image* im : {&a, &b}) {
      EXPECT_EQ(im->dims, e.dims);
      for (int x = 0; x < 3; ++x) EXPECT_NEAR(im->spacing[std::size_t(x)], e.spacing[std::size_t(x)], 1e-6);
      EXPECT_EQ(im->voxel_type, "uint8");
      EXPECT_TRUE(im->warning.empty()) << im->warning;
    }
    EXPECT_EQ(a.origin, (std::array<double, 3>{{0.0, 0.0, 0.0}}));
    const auto h = histogram(a.labels);
    EXPECT_EQ(h.size(), e.distinct);
    EXPECT_EQ(h, e.counts);
    EXPECT_TRUE(a.labels == b.labels) << "NRRD and NIfTI voxels differ";
  }
}

TEST(ReadLabelImage, NiftiOriginIsSformTranslation) {
  const std::string p = shared_dir + "/totalseg_abdomen_small.nii.gz";
  if (!exists(p)) GTEST_SKIP() << "shared data folder absent";
  const Label_image im = read_label_image(p);
  // The float32 sform translation (-177.95632934570312f, ...) read as its
  // shortest decimal, like every NIfTI geometry field.
  EXPECT_EQ(im.origin[0], -177.95633);
  EXPECT_EQ(im.origin[1], 11.319);
  EXPECT_EQ(im.origin[2], 94.30176);
  EXPECT_EQ(float(im.origin[0]), -177.95632934570312f);
}

TEST(ReadScalarImage, CleaverSpheresIndicatorFields) {
  if (!exists(shared_dir + "/cleaver_spheres_ind1.nrrd")) GTEST_SKIP() << "shared data folder absent";
  std::vector<Scalar_image> f;
  for (int i = 1; i <= 4; ++i) {
    const std::string p = shared_dir + "/cleaver_spheres_ind" + std::to_string(i) + ".nrrd";
    const std::string err = error_of(p);
    EXPECT_TRUE(contains(err, "voxel type float with non-integer values: this looks like an indicator field, not a label image")) << err;
    EXPECT_TRUE(contains(err, p)) << err;
    f.push_back(read_scalar_image(p));
    EXPECT_EQ(f.back().dims, (std::array<std::size_t, 3>{{28, 28, 28}}));
    EXPECT_EQ(f.back().voxel_type, "float");
    const auto mm = std::minmax_element(f.back().values.begin(), f.back().values.end());
    EXPECT_GE(*mm.first, -4.7f);
    EXPECT_LE(*mm.second, 1.0f);
    const Scalar_image g = read_scalar_image(shared_dir + "/cleaver_spheres_ind" + std::to_string(i) + ".nii.gz");
    EXPECT_TRUE(g.values == f.back().values);
  }
  std::map<int, std::size_t> argmax;
  for (std::size_t v = 0; v < f[0].values.size(); ++v) {
    int best = 0;
    for (int m = 1; m < 4; ++m)
      if (f[std::size_t(m)].values[v] > f[std::size_t(best)].values[v]) best = m;
    ++argmax[best + 1];
  }
  const std::map<int, std::size_t> expected{{1, 7463}, {2, 2924}, {3, 5714}, {4, 5851}};
  EXPECT_EQ(argmax, expected);
}

TEST(ReadScalarImage, NiftiSlopeProbabilityMap) {
  const std::string p = shared_dir + "/b2m_usc195_tpm_c1.nii.gz";
  if (!exists(p)) GTEST_SKIP() << "shared data folder absent";
  const std::string err = error_of(p);
  EXPECT_TRUE(contains(err, "non-integer")) << err;
  const Scalar_image s = read_scalar_image(p);
  EXPECT_EQ(s.dims, (std::array<std::size_t, 3>{{166, 209, 223}}));
  const auto mm = std::minmax_element(s.values.begin(), s.values.end());
  EXPECT_GE(*mm.first, 0.0f);
  EXPECT_LE(*mm.second, 1.0001f);
  EXPECT_GT(*mm.second, 0.9f);
}

TEST(ReadLabelImage, NrrdVariants) {
  const auto u16 = small_volume<std::uint16_t>();
  const auto i16 = small_volume<std::int16_t>();
  const auto i32 = small_volume<std::int32_t>();
  {  // raw little-endian uint16
    std::vector<unsigned char> b;
    append(b, nrrd_header("ushort", "raw", "little") + "\n");
    const auto d = to_bytes(u16, false);
    b.insert(b.end(), d.begin(), d.end());
    spit(tmp().file("raw16.nrrd"), b);
    const Label_image im = read_label_image(tmp().file("raw16.nrrd"));
    expect_small_geometry(im);
    expect_small_labels(im, 2);
    EXPECT_EQ(im.voxel_type, "uint16");
  }
  {  // raw big-endian int16, CRLF line ends
    std::string h = nrrd_header("short", "raw", "big");
    std::string crlf;
    for (char c : h) crlf += (c == '\n') ? std::string("\r\n") : std::string(1, c);
    std::vector<unsigned char> b;
    append(b, crlf + "\r\n");
    const auto d = to_bytes(i16, true);
    b.insert(b.end(), d.begin(), d.end());
    spit(tmp().file("big16.nrrd"), b);
    const Label_image im = read_label_image(tmp().file("big16.nrrd"));
    expect_small_geometry(im);
    expect_small_labels(im, 0);
  }
  {  // gzip int32 big-endian
    std::vector<unsigned char> b;
    append(b, nrrd_header("int32", "gzip", "big") + "\n");
    const auto d = gzip(to_bytes(i32, true));
    b.insert(b.end(), d.begin(), d.end());
    spit(tmp().file("gz32.nrrd"), b);
    const Label_image im = read_label_image(tmp().file("gz32.nrrd"));
    expect_small_labels(im, 0);
  }
  {  // ascii
    std::ostringstream s;
    s << nrrd_header("int", "ascii", "little") << "\n";
    for (std::size_t v = 0; v < i32.size(); ++v) s << i32[v] << ((v % 7 == 6) ? "\n" : " ");
    std::vector<unsigned char> b;
    append(b, s.str());
    spit(tmp().file("ascii.nrrd"), b);
    expect_small_labels(read_label_image(tmp().file("ascii.nrrd")), 0);
  }
  {  // detached header, gzip data, float type with integer values
    std::vector<float> fl(i32.begin(), i32.end());
    spit(tmp().file("detached.raw.gz"), gzip(to_bytes(fl, false)));
    std::vector<unsigned char> b;
    append(b, nrrd_header("float", "gzip", "little", "data file: detached.raw.gz\n"));
    spit(tmp().file("detached.nhdr"), b);
    const Label_image im = read_label_image(tmp().file("detached.nhdr"));
    expect_small_geometry(im);
    expect_small_labels(im, 0);
    EXPECT_EQ(im.voxel_type, "float");
  }
  {  // "spacings" instead of space directions; byte skip -1; flipped axis warning
    std::ostringstream s;
    s << "NRRD0004\ntype: uint16\ndimension: 3\nsizes: 7 5 4\nspacings: 0.5 2 1.25\nendian: little\n"
         "encoding: raw\nbyte skip: -1\n\nJUNK";
    std::vector<unsigned char> b;
    append(b, s.str());
    const auto d = to_bytes(u16, false);
    b.insert(b.end(), d.begin(), d.end());
    spit(tmp().file("spacings.nrrd"), b);
    const Label_image im = read_label_image(tmp().file("spacings.nrrd"));
    expect_small_geometry(im, false);
    expect_small_labels(im, 2);

    std::vector<unsigned char> c;
    std::string h = nrrd_header("ushort", "raw", "little");
    h.replace(h.find("(0.5,0,0)"), 9, "(-0.5,0,0)");
    append(c, h + "\n");
    c.insert(c.end(), d.begin(), d.end());
    spit(tmp().file("flip.nrrd"), c);
    const Label_image f = read_label_image(tmp().file("flip.nrrd"));
    EXPECT_DOUBLE_EQ(f.spacing[0], 0.5);
    EXPECT_TRUE(contains(f.warning, "ignored")) << f.warning;
  }
}

TEST(ReadLabelImage, NiftiAndInrVariants) {
  const auto i16 = small_volume<std::int16_t>();
  const auto u8 = small_volume<std::uint8_t>();
  for (bool big : {false, true}) {
    const auto b = nifti_bytes(4, 16, to_bytes(i16, false), big);
    spit(tmp().file("t.nii"), b);
    const Label_image im = read_label_image(tmp().file("t.nii"));
    expect_small_geometry(im);
    expect_small_labels(im, 0);
    EXPECT_EQ(im.voxel_type, "int16");
    spit(tmp().file("t.nii.gz"), gzip(b));
    const Label_image g = read_label_image(tmp().file("t.nii.gz"));
    expect_small_geometry(g);
    expect_small_labels(g, 0);
  }
  {  // scl_slope 2, inter -4: labels 2*v-4 (integer: accepted)
    spit(tmp().file("slope.nii"), nifti_bytes(2, 8, u8, false, 2.f, -4.f));
    const Label_image im = read_label_image(tmp().file("slope.nii"));
    for (std::size_t v = 0; v < u8.size(); ++v) ASSERT_EQ(im.labels[v], 2 * int(u8[v]) - 4);
    // slope 0.5: non-integer -> error; scalar reader applies it
    spit(tmp().file("half.nii"), nifti_bytes(2, 8, u8, false, 0.5f, 0.f));
    EXPECT_TRUE(contains(error_of(tmp().file("half.nii")), "non-integer"));
    const Scalar_image s = read_scalar_image(tmp().file("half.nii"));
    for (std::size_t v = 0; v < u8.size(); ++v) ASSERT_FLOAT_EQ(s.values[v], 0.5f * float(u8[v]));
  }
  {  // 4D with dim[4] = 1 is fine; dim[4] = 2 is not
    auto d2 = to_bytes(i16, false);
    spit(tmp().file("d4.nii"), nifti_bytes(4, 16, d2, false, 0, 0, {{4, 7, 5, 4, 1, 1, 1, 1}}));
    expect_small_labels(read_label_image(tmp().file("d4.nii")), 0);
    d2.insert(d2.end(), d2.begin(), d2.end());
    spit(tmp().file("d4b.nii"), nifti_bytes(4, 16, d2, false, 0, 0, {{4, 7, 5, 4, 2, 1, 1, 1}}));
    EXPECT_TRUE(contains(error_of(tmp().file("d4b.nii")), "bad dimension count"));
  }
  {  // INR: little (decm) and big (sun) endian, raw and gzip
    const auto u16 = small_volume<std::uint16_t>();
    spit(tmp().file("t.inr"), inr_bytes("unsigned fixed", 16, "decm", to_bytes(u16, false)));
    Label_image im = read_label_image(tmp().file("t.inr"));
    expect_small_geometry(im, false);
    expect_small_labels(im, 2);
    const auto big = inr_bytes("signed fixed", 16, "sun", to_bytes(i16, true));
    spit(tmp().file("big.inr.gz"), gzip(big));
    im = read_label_image(tmp().file("big.inr.gz"));
    expect_small_geometry(im, false);
    expect_small_labels(im, 0);
  }
  {  // sniffing an unknown extension
    spit(tmp().file("nifti.img3d"), nifti_bytes(4, 16, to_bytes(i16, false), false));
    expect_small_labels(read_label_image(tmp().file("nifti.img3d")), 0);
  }
}

TEST(ReadLabelImage, Image3Conversion) {
  const auto u16 = small_volume<std::uint16_t>();
  _image* raw = ::_createImage(7, 5, 4, 1, 0.5, 2.0, 1.25, 2, WK_FIXED, SGN_UNSIGNED);
  ASSERT_NE(raw, nullptr);
  std::memcpy(raw->data, u16.data(), u16.size() * 2);
  raw->tx = 1.f;
  raw->ty = -2.f;
  raw->tz = 3.5f;
  CGAL::Image_3 image(raw);
  const Label_image im = CGAL::Lattice_cleaving_3::label_image_from_Image_3(image);
  expect_small_geometry(im);
  expect_small_labels(im, 2);
  EXPECT_EQ(im.voxel_type, "uint16");
  const Domain dom = CGAL::make_labeled_image_cleaving_domain_3<K>(image, kw::indicators = Indicators::bspline1);
  EXPECT_EQ(dom.number_of_materials(), 11);
  EXPECT_EQ(dom.material_label(0), 0);
  EXPECT_DOUBLE_EQ(dom.bbox().xmin(), 0.75);
  // INR written by CGAL ImageIO, read by the native reader.
  ASSERT_EQ(::_writeImage(image.image(), tmp().file("cgal.inr").c_str()), 0);
  const Label_image back = read_label_image(tmp().file("cgal.inr"));
  EXPECT_EQ(back.labels, im.labels);
  EXPECT_DOUBLE_EQ(back.spacing[1], 2.0);
}

TEST(ReadLabelImage, Errors) {
  std::string e = error_of(tmp().file("no_such_file.nrrd"));
  EXPECT_TRUE(contains(e, "no_such_file.nrrd") && contains(e, "no such file")) << e;

  spit(tmp().file("x.xyz"), std::vector<unsigned char>(1000, 'x'));
  e = error_of(tmp().file("x.xyz"));
  EXPECT_TRUE(contains(e, "unknown image format") && contains(e, ".nrrd") && contains(e, ".nii.gz")) << e;

  e = error_of(tmp().path);  // a directory
  EXPECT_FALSE(e.empty());

  const auto u16 = to_bytes(small_volume<std::uint16_t>(), false);
  auto write_nrrd = [&](const std::string& name, const std::string& header, const std::vector<unsigned char>& data) {
    std::vector<unsigned char> b;
    append(b, header + "\n");
    b.insert(b.end(), data.begin(), data.end());
    spit(tmp().file(name), b);
    return error_of(tmp().file(name));
  };
  std::vector<unsigned char> half(u16.begin(), u16.begin() + 100);
  e = write_nrrd("trunc.nrrd", nrrd_header("uint16", "raw", "little"), half);
  EXPECT_TRUE(contains(e, "truncated data: expected 280 bytes, got 100")) << e;

  auto gz = gzip(u16);
  std::vector<unsigned char> gz_half(gz.begin(), gz.begin() + long(gz.size() / 2));
  e = write_nrrd("trunc_gz.nrrd", nrrd_header("uint16", "gzip", "little"), gz_half);
  EXPECT_TRUE(contains(e, "truncated")) << e;

  auto gz_bad = gz;
  for (std::size_t i = 10; i < gz_bad.size(); ++i) gz_bad[i] = static_cast<unsigned char>(gz_bad[i] ^ 0x5a);
  e = write_nrrd("corrupt_gz.nrrd", nrrd_header("uint16", "gzip", "little"), gz_bad);
  EXPECT_TRUE(contains(e, "corrupt gzip") || contains(e, "truncated")) << e;
  std::vector<unsigned char> not_gz(300, 0x77);
  e = write_nrrd("notgz.nrrd", nrrd_header("uint16", "gzip", "little"), not_gz);
  EXPECT_TRUE(contains(e, "corrupt gzip")) << e;

  // corrupt .nii.gz
  auto nii = gzip(nifti_bytes(4, 16, u16, false));
  nii.resize(nii.size() / 2);
  spit(tmp().file("trunc.nii.gz"), nii);
  e = error_of(tmp().file("trunc.nii.gz"));
  EXPECT_TRUE(contains(e, "trunc.nii.gz") && contains(e, "truncated")) << e;

  e = write_nrrd("dim2.nrrd", "NRRD0004\ntype: uint8\ndimension: 2\nsizes: 4 4\nencoding: raw\n", u16);
  EXPECT_TRUE(contains(e, "bad dimension count")) << e;
  e = write_nrrd("zero.nrrd", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 0 4\nencoding: raw\n", u16);
  EXPECT_TRUE(contains(e, "zero image dimension")) << e;
  e = write_nrrd("huge.nrrd", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 100000 100000 100000\nencoding: raw\n", u16);
  EXPECT_TRUE(contains(e, "too large for memory")) << e;
  e = write_nrrd("overflow.nrrd",
                 "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4294967296 4294967296 4294967296\nencoding: raw\n", u16);
  EXPECT_TRUE(contains(e, "overflow")) << e;
  e = write_nrrd("block.nrrd", "NRRD0004\ntype: block\ndimension: 3\nsizes: 4 4 4\nencoding: raw\n", u16);
  EXPECT_TRUE(contains(e, "unsupported NRRD voxel type 'block'")) << e;
  e = write_nrrd("bz.nrrd", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 4 4\nencoding: bzip2\n", u16);
  EXPECT_TRUE(contains(e, "unsupported NRRD encoding")) << e;
  e = write_nrrd("noendian.nrrd", "NRRD0004\ntype: uint16\ndimension: 3\nsizes: 7 5 4\nencoding: raw\n", u16);
  EXPECT_TRUE(contains(e, "endian")) << e;
  e = write_nrrd("garbled.nrrd", "NRRD0004\ntype uint8\n", u16);
  EXPECT_TRUE(contains(e, "malformed NRRD header line")) << e;
  e = write_nrrd("garbled2.nrrd", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 four 4\n", u16);
  EXPECT_TRUE(contains(e, "malformed NRRD sizes")) << e;
  e = write_nrrd("nodata.nhdr", nrrd_header("uint16", "raw", "little", "data file: missing.raw\n"), {});
  EXPECT_TRUE(contains(e, "missing.raw") && contains(e, "no such file")) << e;

  // float with non-integer values
  std::vector<float> fl(140, 0.25f);
  e = write_nrrd("float.nrrd", nrrd_header("float", "raw", "little"), to_bytes(fl, false));
  EXPECT_TRUE(contains(e, "voxel type float with non-integer values: this looks like an indicator field, not a label image"))
      << e;

  // NIfTI: unsupported datatype (complex64 = 32), pair magic
  spit(tmp().file("cplx.nii"), nifti_bytes(32, 64, std::vector<unsigned char>(140 * 8), false));
  e = error_of(tmp().file("cplx.nii"));
  EXPECT_TRUE(contains(e, "unsupported NIfTI datatype 32")) << e;
  auto pair = nifti_bytes(4, 16, u16, false);
  std::memcpy(pair.data() + 344, "ni1", 3);
  spit(tmp().file("pair.nii"), pair);
  EXPECT_TRUE(contains(error_of(tmp().file("pair.nii")), "not supported"));
  spit(tmp().file("short.nii"), std::vector<unsigned char>(pair.begin(), pair.begin() + 200));
  EXPECT_TRUE(contains(error_of(tmp().file("short.nii")), "truncated NIfTI header"));
  auto tr = nifti_bytes(4, 16, u16, false);
  tr.resize(tr.size() - 10);
  spit(tmp().file("trunc.nii"), tr);
  e = error_of(tmp().file("trunc.nii"));
  EXPECT_TRUE(contains(e, "truncated data: expected 280 bytes, got 270")) << e;

  // INR: vector image, truncated
  auto inr = inr_bytes("unsigned fixed", 16, "decm", u16);
  inr.resize(inr.size() - 1);
  spit(tmp().file("trunc.inr"), inr);
  EXPECT_TRUE(contains(error_of(tmp().file("trunc.inr")), "truncated data: expected 280 bytes, got 279"));
  auto vinr = inr_bytes("unsigned fixed", 16, "decm", u16);
  const std::string vs = "VDIM=1";
  auto pos = std::search(vinr.begin(), vinr.end(), vs.begin(), vs.end());
  *(pos + 5) = '3';
  spit(tmp().file("vec.inr"), vinr);
  EXPECT_TRUE(contains(error_of(tmp().file("vec.inr")), "VDIM"));
}

// Random byte mutations and truncations of valid files: every outcome must be
// a successful read or a std::runtime_error (no crash, no other exception).
TEST(ReadLabelImage, FuzzedHeadersNeverCrash) {
  const auto u16 = to_bytes(small_volume<std::uint16_t>(), false);
  std::vector<std::pair<std::string, std::vector<unsigned char>>> seeds;
  {
    std::vector<unsigned char> b;
    append(b, nrrd_header("uint16", "raw", "little") + "\n");
    b.insert(b.end(), u16.begin(), u16.end());
    seeds.emplace_back("f.nrrd", b);
    std::vector<unsigned char> g;
    append(g, nrrd_header("uint16", "gzip", "little") + "\n");
    const auto z = gzip(u16);
    g.insert(g.end(), z.begin(), z.end());
    seeds.emplace_back("g.nrrd", g);
  }
  seeds.emplace_back("f.nii", nifti_bytes(4, 16, u16, false));
  seeds.emplace_back("f.nii.gz", gzip(nifti_bytes(4, 16, u16, false)));
  seeds.emplace_back("f.inr", inr_bytes("unsigned fixed", 16, "decm", u16));
  seeds.emplace_back("mickey.nrrd", slurp(test_dir + "/cleaver_mickey.nrrd"));
  std::mt19937 rng(12345);
  int ok = 0, failed = 0;
  for (const auto& s : seeds) {
    const std::string path = tmp().file("fuzz_" + s.first);
    const std::size_t header_len = std::min<std::size_t>(s.second.size(), s.first.find("nii") != std::string::npos ? 352 : 260);
    auto attempt = [&](const std::vector<unsigned char>& b) {
      spit(path, b);
      try {
        read_label_image(path);
        ++ok;
      } catch (const std::runtime_error&) {
        ++failed;
      }
    };
    for (std::size_t len = 0; len < header_len; len += 3)
      attempt(std::vector<unsigned char>(s.second.begin(), s.second.begin() + long(len)));
    for (int it = 0; it < 250; ++it) {
      auto b = s.second;
      const int flips = 1 + int(rng() % 4);
      for (int f = 0; f < flips; ++f) {
        const std::size_t at = rng() % header_len;
        const unsigned r = rng() % 4;
        b[at] = r == 0 ? static_cast<unsigned char>(rng()) : r == 1 ? '9' : r == 2 ? ' ' : '\n';
      }
      attempt(b);
    }
  }
  EXPECT_GT(failed, 0);
  EXPECT_GT(ok, 0);
}

// =================================================================== domain

namespace {

// argmax with ties to the smallest index over all materials, from indicators()
int argmax_of(const Domain& d, const Point& p, std::vector<double>& vals) {
  const int K_ = d.number_of_materials();
  std::vector<int> all(static_cast<std::size_t>(K_));
  for (int m = 0; m < K_; ++m) all[std::size_t(m)] = m;
  vals.resize(std::size_t(K_));
  d.indicators(p, all.data(), K_, vals.data());
  int best = 0;
  for (int m = 1; m < K_; ++m)
    if (vals[std::size_t(m)] > vals[std::size_t(best)]) best = m;
  return best;
}

Point random_point(const Domain& d, std::mt19937& rng, double margin = 0.0) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const auto& b = d.bbox();
  auto c = [&](double lo, double hi) { return lo - margin + u(rng) * (hi - lo + 2 * margin); };
  return Point(c(b.xmin(), b.xmax()), c(b.ymin(), b.ymax()), c(b.zmin(), b.zmax()));
}

const Label_image& mickey() {
  static const Label_image im = read_label_image(test_dir + "/cleaver_mickey.nrrd");
  return im;
}
const Label_image& abdomen() {
  static const Label_image im = read_label_image(test_dir + "/totalseg_abdomen_small.nrrd");
  return im;
}

}  // namespace

TEST(LabeledImageDomain, ArbitraryLabelsRoundTrip) {
  const std::array<std::size_t, 3> dims{{4, 3, 2}};
  std::vector<std::int32_t> labels(24);
  const int values[3] = {1000, -3, 7};
  for (std::size_t v = 0; v < 24; ++v) labels[v] = values[(v * 7) % 3];
  const Domain d(labels, dims, {{1, 1, 1}}, {{0, 0, 0}});
  ASSERT_EQ(d.number_of_materials(), 3);
  EXPECT_EQ(d.material_label(0), -3);
  EXPECT_EQ(d.material_label(1), 7);
  EXPECT_EQ(d.material_label(2), 1000);
  EXPECT_EQ(d.material_of_label(7), 1);
  EXPECT_EQ(d.material_of_label(8), -1);
  EXPECT_EQ(d.voxel_count(0) + d.voxel_count(1) + d.voxel_count(2), 24u);
  for (std::size_t k = 0; k < 2; ++k)
    for (std::size_t j = 0; j < 3; ++j)
      for (std::size_t i = 0; i < 4; ++i) {
        const int m = d.voxel_material(i, j, k);
        EXPECT_EQ(d.material_label(m), labels[i + 4 * (j + 3 * k)]);
      }
  // Sparse label range (> 2^24 apart) takes the hash-map path.
  std::vector<std::int32_t> sparse(24, -2000000000);
  sparse[5] = 2000000000;
  sparse[6] = 0;
  const Domain s(sparse, dims, {{1, 1, 1}}, {{0, 0, 0}});
  ASSERT_EQ(s.number_of_materials(), 3);
  EXPECT_EQ(s.material_label(0), -2000000000);
  EXPECT_EQ(s.material_label(1), 0);
  EXPECT_EQ(s.material_label(2), 2000000000);
  EXPECT_EQ(s.voxel_material(1, 1, 0), 2);
  EXPECT_EQ(s.voxel_count(0), 22u);
}

TEST(LabeledImageDomain, FromLabelImageAndRawArrays) {
  const Domain d(mickey());
  ASSERT_EQ(d.number_of_materials(), 5);
  for (int m = 0; m < 5; ++m) EXPECT_EQ(d.material_label(m), m + 1);
  EXPECT_EQ(d.voxel_count(4), 27u);
  EXPECT_EQ(d.voxel_count(0), 232028u);
  EXPECT_EQ(d.storage_bytes(), 63u * 63u * 63u);
  EXPECT_DOUBLE_EQ(d.sampling_step(), 1.0);
  // The same volume through other label types and the pointer constructor.
  std::vector<std::uint8_t> u8(mickey().labels.begin(), mickey().labels.end());
  std::vector<std::uint16_t> u16(mickey().labels.begin(), mickey().labels.end());
  std::vector<std::int16_t> i16(mickey().labels.begin(), mickey().labels.end());
  const Domain a(u8, mickey().dims, mickey().spacing, mickey().origin);
  const Domain b(u16.data(), mickey().dims, mickey().spacing, mickey().origin);
  const Domain c(i16, mickey().dims, mickey().spacing, mickey().origin);
  std::mt19937 rng(7);
  for (int t = 0; t < 2000; ++t) {
    const Point p = random_point(d, rng);
    const int m = d.material_at(p);
    EXPECT_EQ(a.material_at(p), m);
    EXPECT_EQ(b.material_at(p), m);
    EXPECT_EQ(c.material_at(p), m);
  }
}

TEST(LabeledImageDomain, BoxIsPhysicalExtent) {
  std::vector<std::uint8_t> labels(4 * 5 * 6, 0);
  labels[3] = 1;
  const Domain d(labels, {{4, 5, 6}}, {{0.5, 1.0, 2.0}}, {{1.0, 2.0, 3.0}});
  EXPECT_DOUBLE_EQ(d.bbox().xmin(), 0.75);
  EXPECT_DOUBLE_EQ(d.bbox().xmax(), 1.0 + 3.5 * 0.5);
  EXPECT_DOUBLE_EQ(d.bbox().ymin(), 1.5);
  EXPECT_DOUBLE_EQ(d.bbox().ymax(), 2.0 + 4.5);
  EXPECT_DOUBLE_EQ(d.bbox().zmin(), 2.0);
  EXPECT_DOUBLE_EQ(d.bbox().zmax(), 3.0 + 5.5 * 2.0);
  EXPECT_DOUBLE_EQ(d.sampling_step(), 0.5);
  const Point c = d.voxel_center(3, 0, 0);
  EXPECT_DOUBLE_EQ(c.x(), 2.5);
  EXPECT_EQ(d.material_at(c), 1);
  EXPECT_DOUBLE_EQ(d.indicator(1, c), 1.0);
  // Outside the image: border replication.
  EXPECT_EQ(d.material_at(Point(100.0, 2.0, 3.0)), 1);
  EXPECT_EQ(d.material_at(Point(-100.0, -50.0, 3.0)), 0);
  EXPECT_EQ(d.material_at(Point(std::nan(""), 2.0, 3.0)), 0);
}

TEST(LabeledImageDomain, PartitionOfUnityAndRange) {
  for (Indicators ind : all_indicators) {
    const Domain d(abdomen(), kw::indicators = ind);
    std::mt19937 rng(static_cast<std::uint32_t>(ind));
    std::vector<double> vals;
    for (int t = 0; t < 3000; ++t) {
      const Point p = random_point(d, rng, 2.0);
      argmax_of(d, p, vals);
      double sum = 0;
      for (double v : vals) {
        EXPECT_GE(v, 0.0);
        EXPECT_LE(v, 1.0 + 1e-12);
        sum += v;
      }
      ASSERT_NEAR(sum, 1.0, 1e-12) << name_of(ind);
    }
  }
}

TEST(LabeledImageDomain, MaterialAtIsArgmaxOfIndicators) {
  for (Indicators ind : all_indicators) {
    const Domain d(abdomen(), kw::indicators = ind);
    std::mt19937 rng(100u + std::uint32_t(ind));
    std::vector<double> vals;
    int mismatches = 0, nonuniform = 0;
    const int n = d.smoothing_degree() == 1 ? 100000 : 40000;
    for (int t = 0; t < n; ++t) {
      Point p = random_point(d, rng, 1.0);
      if (t % 4 == 1) {  // snap to voxel centres / faces / corners: zero weights and exact ties
        const double q = (t % 8 == 1) ? 1.0 : 0.5;
        p = Point(std::round(p.x() / 3.0 / q) * q * 3.0, std::round(p.y() / 3.0 / q) * q * 3.0,
                  std::round(p.z() / 3.0 / q) * q * 3.0);
      }
      const int m = d.material_at(p);
      const int a = argmax_of(d, p, vals);
      if (m != a) ++mismatches;
      if (vals[std::size_t(m)] < 1.0) ++nonuniform;
      // indicator() is bit-identical to indicators()
      if (t % 16 == 0) {
        for (int k = 0; k < d.number_of_materials(); ++k) {
          ASSERT_EQ(d.indicator(k, p), vals[std::size_t(k)]);
        }
      }
    }
    EXPECT_EQ(mismatches, 0) << name_of(ind);
    EXPECT_GT(nonuniform, 100) << "the random points should hit interfaces";
  }
}

TEST(LabeledImageDomain, TiesGoToTheSmallestMaterial) {
  // Two voxels: labels 9 | 4. Midway (x = 0.5) both indicators are 0.5
  // (exactly for faithful and degree 1; up to the rounding of the sums for
  // degrees 2, 3).
  const std::vector<std::int32_t> labels{9, 4};
  for (Indicators ind : all_indicators) {
    const Domain d(labels, {{2, 1, 1}}, {{1, 1, 1}}, {{0, 0, 0}}, kw::indicators = ind);
    const Point mid(0.5, 0.0, 0.0);
    const double f0 = d.indicator(0, mid), f1 = d.indicator(1, mid);
    // faithful: off by the face bias (2^-16), which gives the face to voxel 1
    const double tolerance = ind == Indicators::faithful ? 1.0 / 65536 : 1e-15;
    EXPECT_NEAR(f0, 0.5, tolerance);
    EXPECT_NEAR(f1, 0.5, tolerance);
    if (ind == Indicators::bspline1) {
      EXPECT_EQ(f0, f1);
    }
    if (ind == Indicators::faithful) {  // a face belongs to the voxel on its + side
      EXPECT_GT(f0, f1);
    }
    EXPECT_EQ(d.material_at(mid), f1 > f0 ? 1 : 0);  // material 0 = label 4
    EXPECT_EQ(d.material_at(Point(0.49, 0, 0)), 1);
    EXPECT_EQ(d.material_at(Point(0.51, 0, 0)), 0);
  }
  // An exact tie between three materials (degree 1, point at the common corner
  // of a 2x2x1 block with labels 8 8 / 3 6): f = 0.5, 0.25, 0.25.
  const std::vector<std::int32_t> block{3, 6, 8, 8};
  const Domain t(block, {{2, 2, 1}}, {{1, 1, 1}}, {{0, 0, 0}}, kw::indicators = Indicators::bspline1);
  const Point corner(0.5, 0.5, 0.0);
  EXPECT_EQ(t.indicator(0, corner), t.indicator(1, corner));
  EXPECT_EQ(t.material_at(corner), 2);
  const Point edge(0.5, 0.0, 0.0);  // 3 | 6 tie: the smaller material index (label 3)
  EXPECT_EQ(t.indicator(0, edge), t.indicator(1, edge));
  EXPECT_EQ(t.material_at(edge), 0);
  // Faithful: no tie on a face, the voxel on its + side owns it (label 6);
  // at the corner the majority (label 8) still wins.
  const Domain f(block, {{2, 2, 1}}, {{1, 1, 1}}, {{0, 0, 0}});
  EXPECT_EQ(f.material_at(corner), 2);
  EXPECT_GT(f.indicator(1, edge), f.indicator(0, edge));
  EXPECT_EQ(f.material_at(edge), 1);
}

TEST(LabeledImageDomain, Continuity) {
  for (Indicators ind : all_indicators) {
    const Domain d(mickey(), kw::indicators = ind);
    std::mt19937 rng(55u + std::uint32_t(ind));
    std::normal_distribution<double> g(0.0, 1.0);
    double worst = 0;
    for (int t = 0; t < 3000; ++t) {
      const Point p = random_point(d, rng);
      const double h = 1e-7;
      const Point q(p.x() + h * g(rng), p.y() + h * g(rng), p.z() + h * g(rng));
      const double dist = std::sqrt(CGAL::squared_distance(p, q));
      for (int m = 0; m < d.number_of_materials(); ++m)
        worst = std::max(worst, std::abs(d.indicator(m, p) - d.indicator(m, q)) / dist);
    }
    // Lipschitz constant of the B-spline indicators is at most ~sqrt(3) per
    // voxel; the sharpened tent's 1D slopes are multiplied by the sharpness.
    EXPECT_LT(worst, 3.0 * d.indicator_sharpness()) << name_of(ind);
  }
}

TEST(LabeledImageDomain, VoxelCentresInUniformRegions) {
  const Label_image& im = mickey();
  for (Indicators ind : all_indicators) {
    const Domain d(im, kw::indicators = ind);
    std::size_t tested = 0;
    for (std::size_t k = 2; k + 2 < 63; k += 3)
      for (std::size_t j = 2; j + 2 < 63; ++j)
        for (std::size_t i = 2; i + 2 < 63; ++i) {
          const int l = im(i, j, k);
          bool uniform = true;
          for (int c = -2; c <= 2 && uniform; ++c)
            for (int b = -2; b <= 2 && uniform; ++b)
              for (int a = -2; a <= 2 && uniform; ++a)
                uniform = im(i + std::size_t(a), j + std::size_t(b), k + std::size_t(c)) == l;
          if (!uniform) continue;
          ++tested;
          const Point p = d.voxel_center(i, j, k);
          ASSERT_EQ(d.material_label(d.material_at(p)), l);
          ASSERT_NEAR(d.indicator(d.material_at(p), p), 1.0, 1e-12);
        }
    EXPECT_GT(tested, 10000u);
    // Degree 1 and faithful interpolate: every voxel centre has its own voxel's material.
    if (d.smoothing_degree() == 1) {
      for (std::size_t k = 0; k < 63; k += 5)
        for (std::size_t j = 0; j < 63; ++j)
          for (std::size_t i = 0; i < 63; ++i) {
            ASSERT_EQ(d.material_label(d.material_at(d.voxel_center(i, j, k))), im(i, j, k));
          }
    }
  }
}

// A rasterized ball of radius 10 voxels: the f_in = f_out crossing along rays
// from the centre lies within half a voxel of radius 10.
TEST(LabeledImageDomain, RasterizedBallIsSubVoxelAccurate) {
  const std::size_t n = 40;
  const double R = 10.0;
  const std::array<std::array<double, 3>, 3> centres{{{{19.5, 19.5, 19.5}}, {{20.0, 20.0, 20.0}}, {{19.73, 20.18, 19.91}}}};
  std::mt19937 rng(2024);
  std::normal_distribution<double> g(0.0, 1.0);
  for (const auto& ctr : centres) {
    std::vector<std::int16_t> labels(n * n * n);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t j = 0; j < n; ++j)
        for (std::size_t i = 0; i < n; ++i) {
          const double dx = double(i) - ctr[0], dy = double(j) - ctr[1], dz = double(k) - ctr[2];
          labels[i + n * (j + n * k)] = (dx * dx + dy * dy + dz * dz <= R * R) ? 5 : -1;
        }
    for (Indicators ind : all_indicators) {
      const Domain d(labels, {{n, n, n}}, {{1, 1, 1}}, {{0, 0, 0}}, kw::indicators = ind);
      ASSERT_EQ(d.material_label(1), 5);
      double worst = 0;
      for (int r = 0; r < 300; ++r) {
        double u[3] = {g(rng), g(rng), g(rng)};
        const double len = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
        if (r < 6) {  // the axis directions
          u[0] = u[1] = u[2] = 0;
          u[r / 2] = (r % 2) ? -len : len;
        }
        auto at = [&](double t) {
          return Point(ctr[0] + t * u[0] / len, ctr[1] + t * u[1] / len, ctr[2] + t * u[2] / len);
        };
        auto phi = [&](double t) {
          const int mats[2] = {0, 1};
          double v[2];
          d.indicators(at(t), mats, 2, v);
          return v[1] - v[0];
        };
        double lo = 7.0, hi = 13.0;
        ASSERT_GT(phi(lo), 0.0);
        ASSERT_LT(phi(hi), 0.0);
        for (int it = 0; it < 50; ++it) {
          const double mid = 0.5 * (lo + hi);
          (phi(mid) > 0.0 ? lo : hi) = mid;
        }
        worst = std::max(worst, std::abs(0.5 * (lo + hi) - R));
        // material_at agrees with the sign just inside / outside the crossing
        EXPECT_EQ(d.material_at(at(lo - 1e-9)), 1);
      }
      // Half a voxel is the rasterization limit: with the centre on a voxel
      // centre, the voxel at distance exactly 10 on each axis is inside and its
      // neighbour at 11 outside, so the axis crossing is at 10.5 for degree 1.
      // The faithful indicators keep the voxel cubes, whose union reaches up
      // to sqrt(3)/2 voxel past the sphere (a cube corner of a voxel centre
      // just inside it).
      if (ind == Indicators::faithful) {
        EXPECT_LE(worst, std::sqrt(3.0) / 2 + 1e-9) << name_of(ind) << " centre " << ctr[0];
      } else {
        EXPECT_LE(worst, 0.5 + 1e-9) << name_of(ind) << " centre " << ctr[0];
        if (ctr[0] != 20.0) {
          EXPECT_LT(worst, 0.45) << name_of(ind) << " centre " << ctr[0];
        }
      }
      std::printf("ball centre (%.2f, %.2f, %.2f), %s: max |r - 10| = %.3f voxel\n", ctr[0], ctr[1], ctr[2],
                  name_of(ind), worst);
    }
  }
}

TEST(LabeledImageDomain, ManyLabelsUseTwoBytesPerVoxel) {
  const std::array<std::size_t, 3> dims{{20, 20, 20}};
  std::vector<std::int32_t> labels(8000);
  for (std::size_t v = 0; v < labels.size(); ++v) labels[v] = std::int32_t((v / 7) % 300) * 3 - 50;
  const Domain d(labels, dims, {{1, 1, 1}}, {{0, 0, 0}});
  EXPECT_EQ(d.number_of_materials(), 300);
  EXPECT_EQ(d.storage_bytes(), 2u * 8000u);
  EXPECT_EQ(d.material_label(299), 299 * 3 - 50);
  std::mt19937 rng(9);
  std::vector<double> vals;
  for (int t = 0; t < 3000; ++t) {
    const Point p = random_point(d, rng);
    ASSERT_EQ(d.material_at(p), argmax_of(d, p, vals));
  }
}

TEST(LabeledImageDomain, SingleLabelIsOneMaterial) {
  const std::vector<std::uint8_t> labels(27, 42);
  const Domain d(labels, {{3, 3, 3}}, {{1, 1, 1}}, {{0, 0, 0}});
  EXPECT_EQ(d.number_of_materials(), 1);
  EXPECT_EQ(d.material_label(0), 42);
  EXPECT_EQ(d.material_at(Point(0.3, 1.2, 2.1)), 0);
  EXPECT_DOUBLE_EQ(d.indicator(0, Point(0.3, 1.2, 2.1)), 1.0);
}

TEST(LabeledImageDomain, BadInput) {
  const std::vector<std::uint8_t> labels(24, 1);
  const std::array<std::size_t, 3> dims{{4, 3, 2}};
  auto bad = [&](std::array<std::size_t, 3> dd, std::array<double, 3> sp, double sharpness, std::size_t size,
                 const std::string& what) {
    std::vector<std::uint8_t> l(size, 1);
    try {
      Domain d(l, dd, sp, {{0, 0, 0}}, kw::indicator_sharpness = sharpness);
      ADD_FAILURE() << "no exception for " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_TRUE(contains(e.what(), what)) << e.what();
    }
  };
  bad({{4, 0, 2}}, {{1, 1, 1}}, 4, 0, "empty volume");
  bad(dims, {{1, 0, 1}}, 4, 24, "spacing");
  bad(dims, {{1, -1, 1}}, 4, 24, "spacing");
  bad(dims, {{1, std::nan(""), 1}}, 4, 24, "spacing");
  bad(dims, {{1, HUGE_VAL, 1}}, 4, 24, "spacing");
  bad(dims, {{1, 1, 1}}, 0.5, 24, "indicator_sharpness");
  bad(dims, {{1, 1, 1}}, 65, 24, "indicator_sharpness");
  bad(dims, {{1, 1, 1}}, std::nan(""), 24, "indicator_sharpness");
  bad(dims, {{1, 1, 1}}, 4, 23, "need 24");
  EXPECT_THROW(Domain(static_cast<const std::uint8_t*>(nullptr), dims, {{1, 1, 1}}, {{0, 0, 0}}), std::invalid_argument);
  EXPECT_THROW(Domain(labels, dims, {{1, 1, 1}}, {{0, HUGE_VAL, 0}}), std::invalid_argument);
  EXPECT_THROW(Domain(Label_image{}), std::invalid_argument);
}

// What survives smoothing (documented in doc/label_images.md): an isolated
// voxel, a 1-voxel-thick line and a 1-voxel-thick sheet of label 1 in label 0.
TEST(LabeledImageDomain, ThinStructuresVersusSmoothingDegree) {
  const std::size_t n = 9;
  auto make = [&](int kind) {
    std::vector<std::uint8_t> l(n * n * n, 0);
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t j = 0; j < n; ++j)
        for (std::size_t i = 0; i < n; ++i) {
          const bool in = kind == 0 ? (i == 4 && j == 4 && k == 4) : kind == 1 ? (i == 4 && j == 4) : (i == 4);
          l[i + n * (j + n * k)] = in ? 1 : 0;
        }
    return l;
  };
  // survives[kind][indicators]: is the structure's own voxel centre labelled 1?
  // (faithful, bspline1, bspline2, bspline3)
  const bool survives[3][4] = {{true, true, false, false}, {true, true, true, false}, {true, true, true, true}};
  for (int kind = 0; kind < 3; ++kind)
    for (int i = 0; i < 4; ++i) {
      const Domain d(make(kind), {{n, n, n}}, {{1, 1, 1}}, {{0, 0, 0}}, kw::indicators = all_indicators[i]);
      EXPECT_EQ(d.material_at(Point(4, 4, 4)) == 1, survives[kind][i]) << "kind " << kind << " " << name_of(all_indicators[i]);
    }
}
