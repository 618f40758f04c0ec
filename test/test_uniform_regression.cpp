// The uniform mode must not change: `grading(false)` meshes of the test
// volumes and of analytic domains, at the voxel size and at twice it, are
// written as medit files and their SHA-256 compared with the hashes pinned
// in test/data/uniform_regression.sha256 (recorded before the background
// mesh refactoring of issue 9). To re-pin after an intended change, run the
// test with LC3_PIN_UNIFORM_HASHES=1: it rewrites the file.

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/Implicit_functions_cleaving_domain_3.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/make_cleaved_mesh_3.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P = K::Point_3;
using Function = std::function<double(const P&)>;
namespace LC = CGAL::Lattice_cleaving_3;

/// SHA-256 (FIPS 180-4) of a byte string, as lowercase hex.
std::string sha256(const std::string& message) {
  static const std::uint32_t k[64] = {
      0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4, 0xab1c5ed5,
      0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe, 0x9bdc06a7, 0xc19bf174,
      0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f, 0x4a7484aa, 0x5cb0a9dc, 0x76f988da,
      0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7, 0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967,
      0x27b70a85, 0x2e1b2138, 0x4d2c6dfc, 0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85,
      0xa2bfe8a1, 0xa81a664b, 0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070,
      0x19a4c116, 0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
      0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7, 0xc67178f2};
  std::uint32_t h[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                        0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  std::string m = message;
  const std::uint64_t bits = std::uint64_t(message.size()) * 8;
  m.push_back(char(0x80));
  while (m.size() % 64 != 56) m.push_back(0);
  for (int i = 7; i >= 0; --i) m.push_back(char((bits >> (8 * i)) & 0xff));
  auto rotr = [](std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); };
  for (std::size_t block = 0; block < m.size(); block += 64) {
    std::uint32_t w[64];
    for (int i = 0; i < 16; ++i)
      w[i] = std::uint32_t(std::uint8_t(m[block + 4 * i])) << 24 |
             std::uint32_t(std::uint8_t(m[block + 4 * i + 1])) << 16 |
             std::uint32_t(std::uint8_t(m[block + 4 * i + 2])) << 8 |
             std::uint32_t(std::uint8_t(m[block + 4 * i + 3]));
    for (int i = 16; i < 64; ++i) {
      const std::uint32_t s0 = rotr(w[i - 15], 7) ^ rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
      const std::uint32_t s1 = rotr(w[i - 2], 17) ^ rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
      w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    std::uint32_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], hh = h[7];
    for (int i = 0; i < 64; ++i) {
      const std::uint32_t t1 =
          hh + (rotr(e, 6) ^ rotr(e, 11) ^ rotr(e, 25)) + ((e & f) ^ (~e & g)) + k[i] + w[i];
      const std::uint32_t t2 = (rotr(a, 2) ^ rotr(a, 13) ^ rotr(a, 22)) + ((a & b) ^ (a & c) ^ (b & c));
      hh = g;
      g = f;
      f = e;
      e = d + t1;
      d = c;
      c = b;
      b = a;
      a = t1 + t2;
    }
    const std::uint32_t add[8] = {a, b, c, d, e, f, g, hh};
    for (int i = 0; i < 8; ++i) h[i] += add[i];
  }
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (std::uint32_t x : h)
    for (int i = 7; i >= 0; --i) out.push_back(hex[(x >> (4 * i)) & 15]);
  return out;
}

TEST(UniformRegression, Sha256KnownAnswers) {
  EXPECT_EQ(sha256(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256(std::string(1000, 'a')),
            "41edece42d63e8d9bf515a9ba6932e1c20cbc9f5a5d134645adb5db1b9737ea3");
}

template <class Domain>
std::string uniform_medit_hash(const Domain& domain, double h) {
  CGAL::Cleaving_criteria_3<K> criteria(CGAL::parameters::cell_size = h, CGAL::parameters::grading = false);
  const auto mesh = CGAL::make_cleaved_mesh_3(domain, criteria);
  std::ostringstream s;
  EXPECT_TRUE(CGAL::IO::write_MEDIT(s, mesh));
  return sha256(s.str());
}

std::vector<Function> wavy_fields(int n, int seed) {
  std::vector<Function> f;
  for (int m = 0; m < n; ++m) {
    const double a = 1.3 * m + 0.71 * seed, b = 0.9 * m * m + 0.37 * seed, c = 2.1 + 0.4 * m + 0.13 * seed;
    f.push_back([=](const P& p) {
      return std::sin(c * p.x() + a) * std::cos(2.7 * p.y() - b) + std::sin(2.2 * p.z() + 0.7 * a) +
             0.3 * std::cos(c * p.y() + p.z() - b);
    });
  }
  return f;
}

/// Every pinned case: name -> hash of its uniform medit file.
std::map<std::string, std::string> current_hashes() {
  std::map<std::string, std::string> hashes;
  for (const char* name : {"cleaver_mickey", "totalseg_abdomen_small"}) {
    const LC::Label_image image = LC::read_label_image(std::string(LC3_TEST_DATA_DIR) + "/" + name + ".nrrd");
    // The hashes were pinned with the quadratic B-spline, the default before issue 10.
    CGAL::Labeled_image_cleaving_domain_3<K> domain(image, CGAL::parameters::indicators = LC::Label_indicators::bspline2);
    const double voxel = std::min({image.spacing[0], image.spacing[1], image.spacing[2]});
    hashes[std::string(name) + "@1x"] = uniform_medit_hash(domain, voxel);
    hashes[std::string(name) + "@2x"] = uniform_medit_hash(domain, 2 * voxel);
  }
  const K::Iso_cuboid_3 box(-1, -1, -1, 1, 1, 1);
  const P c(0.013, -0.021, 0.007);
  auto dist = [c](const P& p) { return std::sqrt(CGAL::to_double(CGAL::squared_distance(p, c))); };
  const std::vector<Function> ball = {[=](const P& p) { return dist(p) - 0.5; },
                                      [=](const P& p) { return 0.5 - dist(p); }};
  CGAL::Implicit_functions_cleaving_domain_3<K> ball_domain(ball, box);
  hashes["ball@0.05"] = uniform_medit_hash(ball_domain, 0.05);
  hashes["ball@0.1"] = uniform_medit_hash(ball_domain, 0.1);
  CGAL::Implicit_functions_cleaving_domain_3<K> wavy_domain(wavy_fields(5, 3),
                                                            K::Iso_cuboid_3(0, 0, 0, 1.03, 0.61, 0.47));
  hashes["wavy5@0.04"] = uniform_medit_hash(wavy_domain, 0.04);
  hashes["wavy5@0.08"] = uniform_medit_hash(wavy_domain, 0.08);
  return hashes;
}

TEST(UniformRegression, MeditBytesArePinned) {
  const std::string path = std::string(LC3_TEST_DATA_DIR) + "/uniform_regression.sha256";
  const auto hashes = current_hashes();
  if (std::getenv("LC3_PIN_UNIFORM_HASHES")) {
    std::ofstream out(path);
    for (const auto& [name, hash] : hashes) out << hash << "  " << name << "\n";
    ASSERT_TRUE(bool(out)) << path;
    return;
  }
  std::ifstream in(path);
  ASSERT_TRUE(bool(in)) << "missing " << path;
  std::map<std::string, std::string> pinned;
  std::string hash, name;
  while (in >> hash >> name) pinned[name] = hash;
  EXPECT_EQ(pinned.size(), hashes.size());
  for (const auto& [n, h] : hashes) {
    ASSERT_TRUE(pinned.count(n)) << n << " is not pinned";
    EXPECT_EQ(h, pinned[n]) << "the uniform medit output of " << n << " changed";
  }
}

}  // namespace
