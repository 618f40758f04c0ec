// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// fem_compare: the same linear FEM problem on every mesh of the peer suite
// (issue #6). Steady conduction -div(sigma grad u) = 0 with one conductivity
// per material (lc3_bench::conductivity: 1..10), u = 0 on the vertices with
// x <= xmin + tol and u = 1 on those with x >= xmax - tol (the box faces
// x = min and x = max; tol = --tol, default 1/4 voxel given by the script),
// natural (zero-flux) condition elsewhere. Only vertices of boundary faces
// within tol of those planes are clamped. P1 elements, stiffness assembled
// with Eigen, Jacobi-preconditioned CG from u = 0 to a relative residual of
// 1e-8. The CG coefficients give the Lanczos tridiagonal matrix of the
// preconditioned operator: its extreme eigenvalues estimate lambda_max and
// lambda_min and their ratio the condition number of D^-1/2 K D^-1/2.
// Also reported: the conductance u^T K u (should agree between meshes of
// the same domain) and the assembly / solve times.
//
//   fem_compare --mesh M.mesh --result FILE [--tol T] [--max-iterations N]

#include "peer_common.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Sparse>

#include <array>
#include <cmath>
#include <map>

int main(int argc, char** argv) {
  using namespace lc3_bench;
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  const Args a(argc, argv);
  try {
    CGAL::Cleaved_mesh_3<K> mesh;
    {
      std::ifstream in(a.need("mesh"));
      std::string err;
      if (!CGAL::IO::read_MEDIT(in, mesh, &err)) throw std::runtime_error(a.need("mesh") + ": " + err);
    }
    const std::size_t n = mesh.points.size();
    double xmin = 1e300, xmax = -1e300;
    for (const auto& p : mesh.points) {
      xmin = std::min(xmin, CGAL::to_double(p.x()));
      xmax = std::max(xmax, CGAL::to_double(p.x()));
    }
    const double tol = a.real("tol", 1e-6 * (xmax - xmin));
    // 0: free, 1: u = 0, 2: u = 1.
    std::vector<int> kind(n, 0);
    std::vector<char> used(n, 0);
    for (const auto& t : mesh.tetrahedra)
      for (auto v : t) used[v] = 1;
    std::size_t n0 = 0, n1 = 0;
    // Dirichlet nodes: the vertices of boundary faces (seen by one tet) lying
    // within tol of the plane x = xmin (or x = xmax), so that interior
    // vertices close to the plane are not clamped.
    {
      std::map<std::array<std::uint32_t, 3>, int> seen;
      static const int fv[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
      for (const auto& t : mesh.tetrahedra)
        for (const auto& f : fv) {
          std::array<std::uint32_t, 3> k = {t[std::size_t(f[0])], t[std::size_t(f[1])], t[std::size_t(f[2])]};
          std::sort(k.begin(), k.end());
          ++seen[k];
        }
      for (const auto& [k, count] : seen) {
        if (count != 1) continue;
        bool lo = true, hi = true;
        for (auto v : k) {
          const double x = CGAL::to_double(mesh.points[v].x());
          lo = lo && x <= xmin + tol;
          hi = hi && x >= xmax - tol;
        }
        for (auto v : k)
          if (lo && kind[v] == 0) kind[v] = 1, ++n0;
          else if (hi && kind[v] == 0) kind[v] = 2, ++n1;
      }
    }
    std::vector<long> dof(n, -1);
    long nd = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (used[i] && kind[i] == 0) dof[i] = nd++;

    const double t_asm = now_seconds();
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(mesh.tetrahedra.size() * 16);
    Eigen::VectorXd b = Eigen::VectorXd::Zero(nd);
    // Full-system triplets too, for the conductance.
    std::vector<Eigen::Triplet<double>> full;
    full.reserve(mesh.tetrahedra.size() * 16);
    for (std::size_t t = 0; t < mesh.tetrahedra.size(); ++t) {
      const auto& tet = mesh.tetrahedra[t];
      Eigen::Matrix4d M;
      for (int i = 0; i < 4; ++i) {
        const auto& p = mesh.points[tet[std::size_t(i)]];
        M(i, 0) = 1;
        M(i, 1) = CGAL::to_double(p.x());
        M(i, 2) = CGAL::to_double(p.y());
        M(i, 3) = CGAL::to_double(p.z());
      }
      const double vol = std::abs(M.determinant()) / 6.0;
      if (!(vol > 0)) continue;
      const Eigen::Matrix4d C = M.inverse();  // rows 1..3: gradients of the barycentric functions
      const Eigen::Matrix<double, 3, 4> G = C.bottomRows<3>();
      const Eigen::Matrix4d Ke = conductivity(mesh.materials[t]) * vol * (G.transpose() * G);
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) {
          const auto vi = tet[std::size_t(i)], vj = tet[std::size_t(j)];
          full.emplace_back(int(vi), int(vj), Ke(i, j));
          if (dof[vi] < 0) continue;
          if (dof[vj] >= 0) trip.emplace_back(int(dof[vi]), int(dof[vj]), Ke(i, j));
          else if (kind[vj] == 2) b[dof[vi]] -= Ke(i, j);
        }
    }
    Eigen::SparseMatrix<double> A(nd, nd);
    A.setFromTriplets(trip.begin(), trip.end());
    trip.clear();
    trip.shrink_to_fit();
    const double seconds_assembly = now_seconds() - t_asm;

    // Jacobi PCG with the Lanczos coefficients.
    const double t_solve = now_seconds();
    Eigen::VectorXd dinv = A.diagonal().cwiseInverse();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(nd), r = b, z = dinv.cwiseProduct(r), p = z, q(nd);
    double rz = r.dot(z);
    const double bnorm = b.norm();
    const long max_it = long(a.real("max-iterations", 20000));
    std::vector<double> alphas, betas;
    long it = 0;
    double rel = bnorm > 0 ? 1.0 : 0.0;
    while (it < max_it && rel > 1e-8) {
      q.noalias() = A * p;
      const double alpha = rz / p.dot(q);
      x += alpha * p;
      r -= alpha * q;
      z = dinv.cwiseProduct(r);
      const double rz_new = r.dot(z);
      const double beta = rz_new / rz;
      rz = rz_new;
      p = z + beta * p;
      alphas.push_back(alpha);
      betas.push_back(beta);
      ++it;
      rel = r.norm() / bnorm;
    }
    const double seconds_solve = now_seconds() - t_solve;
    // Lanczos tridiagonal T from the CG coefficients.
    double lmin = NAN, lmax = NAN;
    const std::size_t k = alphas.size();
    if (k >= 2) {
      Eigen::VectorXd diag(k), sub(k - 1);
      for (std::size_t j = 0; j < k; ++j) {
        diag[long(j)] = 1.0 / alphas[j] + (j > 0 ? betas[j - 1] / alphas[j - 1] : 0.0);
        if (j + 1 < k) sub[long(j)] = std::sqrt(betas[j]) / alphas[j];
      }
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
      es.computeFromTridiagonal(diag, sub, Eigen::EigenvaluesOnly);
      lmin = es.eigenvalues()[0];
      lmax = es.eigenvalues()[long(k) - 1];
    }
    // Conductance: u^T K u with the full u.
    Eigen::VectorXd u = Eigen::VectorXd::Zero(static_cast<long>(n));
    for (std::size_t i = 0; i < n; ++i) u[long(i)] = dof[i] >= 0 ? x[dof[i]] : (kind[i] == 2 ? 1.0 : 0.0);
    Eigen::SparseMatrix<double> F{long(n), long(n)};
    F.setFromTriplets(full.begin(), full.end());
    const double conductance = u.dot(F * u);
    append_result(a.need("result"), {{"fem_unknowns", std::to_string(nd)},
                                     {"fem_dirichlet_nodes", std::to_string(n0) + "+" + std::to_string(n1)},
                                     {"fem_nonzeros", std::to_string(A.nonZeros())},
                                     {"fem_iterations", std::to_string(it)},
                                     {"fem_relative_residual", num(rel, 3)},
                                     {"fem_lambda_min", num(lmin, 5)},
                                     {"fem_lambda_max", num(lmax, 5)},
                                     {"fem_condition", num(lmax / lmin, 5)},
                                     {"fem_conductance", num(conductance, 8)},
                                     {"fem_seconds_assembly", num(seconds_assembly, 4)},
                                     {"fem_seconds_solve", num(seconds_solve, 4)}});
  } catch (const std::exception& e) {
    std::cerr << "fem_compare: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
