// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// lattice_cleaving._core: the pybind11 bindings behind the Python package
// `lattice_cleaving` (python/lattice_cleaving/__init__.py). One translation
// unit, built from the same headers as cleave3, so a mesh made here is the
// mesh cleave3 makes for the same input and criteria (same writers, same
// bytes). doc/python.md is the user reference.
//
// Threading: the GIL is released while reading, meshing, checking and
// writing. The library calls back into Python only through `Py_callable`
// (progress, sizing field, implicit functions), which re-acquires the GIL,
// polls for signals (Ctrl-C) and aborts the C++ call by throwing
// py::error_already_set, so a KeyboardInterrupt unwinds the mesher and no
// file is ever left half written (the writers are atomic).

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <CGAL/Cleaving_criteria_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/write_VTU.h>
#include <CGAL/IO/write_cleaved_mesh_3.h>
#include <CGAL/IO/write_gmsh.h>
#include <CGAL/IO/write_meshb.h>
#include <CGAL/IO/write_surfaces.h>
#include <CGAL/IO/write_tetgen.h>
#include <CGAL/Indicator_volumes_cleaving_domain_3.h>
#include <CGAL/Labeled_image_cleaving_domain_3.h>
#include <CGAL/Lattice_cleaving_3/IO/atomic_file.h>
#include <CGAL/Lattice_cleaving_3/IO/read_label_image.h>
#include <CGAL/Lattice_cleaving_3/IO/write_check_report.h>
#include <CGAL/Lattice_cleaving_3/IO/write_mesh_files.h>
#include <CGAL/Lattice_cleaving_3/check_mesh.h>
#include <CGAL/Lattice_cleaving_3/internal/BCC_lattice_3.h>
#include <CGAL/Lattice_cleaving_3/sizing_field.h>
#include <CGAL/Lattice_cleaving_3/version.h>
#include <CGAL/make_cleaved_mesh_3.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <locale>
#include <memory>
#include <new>
#include <sstream>
#include <stdexcept>
#include <streambuf>
#include <string>
#include <unordered_map>
#include <vector>

#include <unistd.h>

namespace py = pybind11;

namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Cleaved_mesh_3<K>;
namespace LC = CGAL::Lattice_cleaving_3;

// The numpy views of Mesh::points need the three coordinates of a point to
// be three consecutive doubles.
static_assert(sizeof(K::Point_3) == 3 * sizeof(double), "Epick points are three doubles");

// ------------------------------------------------------------- errors

[[noreturn]] void raise(PyObject* type, const std::string& message) {
  PyErr_SetString(type, message.c_str());
  throw py::error_already_set();
}

/// Runs `f` and turns the library's exceptions into Python ones with the
/// C++ message: bad values -> ValueError, memory -> MemoryError, and
/// std::runtime_error -> `runtime_type` (OSError for reading and writing
/// files, RuntimeError elsewhere). Python errors raised in callbacks
/// (KeyboardInterrupt, an exception of the user's function) pass through.
template <class F>
auto translating(PyObject* runtime_type, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (py::error_already_set&) {
    throw;
  } catch (const std::bad_alloc&) {
    raise(PyExc_MemoryError, "out of memory (try a larger cell_size)");
  } catch (const std::length_error& e) {
    raise(PyExc_MemoryError, e.what());
  } catch (const std::logic_error& e) {  // invalid_argument, domain_error, out_of_range
    raise(PyExc_ValueError, e.what());
  } catch (const std::runtime_error& e) {
    raise(runtime_type, e.what());
  }
}

// ------------------------------------------------------- Python callbacks

/// A Python object the library may copy freely with the GIL released: the
/// reference count lives in a shared_ptr, and the object is released with
/// the GIL held.
class Py_callable {
 public:
  explicit Py_callable(py::object f)
      : f_(new py::object(std::move(f)), [](py::object* p) {
          py::gil_scoped_acquire gil;
          delete p;
        }) {}
  const py::object& get() const { return *f_; }

 private:
  std::shared_ptr<py::object> f_;
};

/// Ctrl-C while the GIL is released only sets a flag; this runs the Python
/// signal handlers (GIL held) and aborts the C++ call if one raised.
void poll_signals() {
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

/// The progress callback handed to the library: polls for Ctrl-C at every
/// report (every 65536 lattice vertices while labelling, at each stage
/// start, ...) and forwards to the user's `progress(stage, fraction)`.
LC::Progress_callback make_progress(py::object user) {
  const bool has_user = !user.is_none();
  if (has_user && !PyCallable_Check(user.ptr())) raise(PyExc_TypeError, "progress must be callable");
  Py_callable f(std::move(user));
  return [f, has_user](const char* stage, double fraction) {
    py::gil_scoped_acquire gil;
    poll_signals();
    if (has_user) f.get()(stage, fraction);
  };
}

// ------------------------------------------------------------- criteria

double as_double(const char* key, py::handle v) {
  if (!PyFloat_Check(v.ptr()) && !PyLong_Check(v.ptr()) &&
      !py::isinstance(v, py::module_::import("numbers").attr("Real")))
    raise(PyExc_TypeError, std::string(key) + " must be a number");
  const double x = v.cast<double>();
  if (!std::isfinite(x)) raise(PyExc_ValueError, std::string(key) + " must be finite");
  return x;
}

/// The keyword arguments of every meshing function: the criteria named as
/// in C++ (CGAL::parameters::...) and the execution options.
const char* const criteria_keywords[] = {"cell_size",         "min_cell_size",        "max_cell_size",
                                         "feature_scale",     "grading_rate",         "sizing_field",
                                         "grading",           "alpha_short",          "alpha_long",
                                         "warp_guard_angle",  "max_lattice_vertices", "max_tetrahedra",
                                         "thin_label_floors", "sliver_pass",          "threads",
                                         "progress",          "memory_limit"};

std::string keyword_list() {
  std::string s;
  for (const char* k : criteria_keywords) s += std::string(s.empty() ? "" : ", ") + k;
  return s;
}

/// Builds the criteria from **kwargs. Unknown keywords are a TypeError (as
/// for any Python function); bad values a ValueError with the library's
/// message.
/// The criteria and the execution options of make_cleaved_mesh_3, read from
/// **kwargs at run time (the C++ keywords are compile-time names).
struct Mesher_arguments {
  LC::Cleaving_parameters p;
  LC::Execution_options run;
  bool sliver_pass = true;  // graded meshes: the default sliver pass (doc/quality.md)
};

Mesher_arguments criteria_parameters(const py::kwargs& kw) {
  Mesher_arguments a;
  LC::Cleaving_parameters& p = a.p;
  for (auto item : kw) {
    const std::string key = py::str(item.first);
    py::handle v = item.second;
    if (key == "cell_size" || key == "min_cell_size") {
      p.cell_size_ = as_double(key.c_str(), v);
    } else if (key == "max_cell_size") {
      p.max_cell_size_ = as_double(key.c_str(), v);
    } else if (key == "grading_rate") {
      p.grading_rate_ = as_double(key.c_str(), v);
    } else if (key == "alpha_short") {
      p.alpha_short_ = as_double(key.c_str(), v);
    } else if (key == "alpha_long") {
      p.alpha_long_ = as_double(key.c_str(), v);
    } else if (key == "warp_guard_angle") {
      p.warp_guard_angle_ = as_double(key.c_str(), v);
      p.warp_guard_angle_given_ = true;
    } else if (key == "grading" || key == "thin_label_floors" || key == "sliver_pass") {
      if (!PyBool_Check(v.ptr())) raise(PyExc_TypeError, key + " must be True or False");
      if (key == "grading")
        p.grading_ = v.cast<bool>();
      else if (key == "thin_label_floors")
        p.thin_label_floors_ = v.cast<bool>();
      else
        a.sliver_pass = v.cast<bool>();
    } else if (key == "threads" || key == "max_lattice_vertices" || key == "memory_limit" ||
               key == "max_tetrahedra") {
      if (!PyLong_Check(v.ptr()) || PyBool_Check(v.ptr()))
        raise(PyExc_TypeError, key + " must be an integer");
      const long long n = v.cast<long long>();
      if (key == "threads") {
        if (n < 0 || n > 1024)
          raise(PyExc_ValueError, "threads must be in [0, 1024] (0: all hardware threads)");
        a.run.threads = unsigned(n);
      } else if (key == "memory_limit") {
        if (n < 0)
          raise(PyExc_ValueError, "memory_limit must be >= 0 (bytes; 0: 80% of the physical memory)");
        a.run.memory_limit = std::size_t(n);
      } else if (key == "max_tetrahedra") {
        if (n < 0) raise(PyExc_ValueError, "max_tetrahedra must be >= 0 (0: no budget)");
        p.max_tetrahedra_ = std::size_t(n);
        p.max_tetrahedra_given_ = true;
      } else {
        if (n < 1) raise(PyExc_ValueError, "max_lattice_vertices must be positive");
        p.max_lattice_vertices_ = std::size_t(n);
      }
    } else if (key == "sizing_field") {
      if (py::isinstance<py::str>(v) || py::isinstance(v, py::module_::import("os").attr("PathLike"))) {
        const std::string path = py::str(py::module_::import("os").attr("fspath")(v));
        p.sizing_field_ = translating(PyExc_OSError, [&] {
          py::gil_scoped_release nogil;
          return LC::sizing_field_from_image(LC::read_scalar_image(path), path);
        });
      } else if (PyCallable_Check(v.ptr())) {
        Py_callable f(py::reinterpret_borrow<py::object>(v));
        p.sizing_field_ = [f](double x, double y, double z) {
          py::gil_scoped_acquire gil;
          poll_signals();
          return f.get()(x, y, z).cast<double>();
        };
      } else {
        raise(PyExc_TypeError, "sizing_field must be a callable f(x, y, z) -> size or the path of a volume");
      }
    } else if (key == "feature_scale") {
      p.feature_scale_ = as_double(key.c_str(), v);
    } else {
      raise(PyExc_TypeError, "unknown keyword argument '" + key + "' (criteria: " + keyword_list() + ")");
    }
  }
  return a;
}

/// The criteria from the values read (the library validates them).
CGAL::Cleaving_criteria_3<K> criteria_of(const LC::Cleaving_parameters& p) {
  return translating(PyExc_RuntimeError, [&] { return CGAL::Cleaving_criteria_3<K>::from_parameters(p); });
}

/// What make_cleaved_mesh_3 gets: the criteria and the execution options.
struct Mesher_setup {
  CGAL::Cleaving_criteria_3<K> criteria;
  LC::Execution_options run;
  bool sliver_pass = true;
};

/// The criteria of **kwargs and the execution options with the progress
/// hook (Ctrl-C polling and the user's callback).
Mesher_setup make_criteria(const py::kwargs& kw, py::object progress) {
  Mesher_arguments a = criteria_parameters(kw);
  a.run.progress = make_progress(std::move(progress));
  return Mesher_setup{criteria_of(a.p), a.run, a.sliver_pass};
}

// ------------------------------------------------------------- the mesh

/// A mesh and how it was made. Shared with Python by shared_ptr; the numpy
/// views keep the Python object (and so the arrays) alive.
struct Py_mesh {
  Mesh mesh;
  LC::Cleaving_statistics stats;
  // mesh_implicit only: lattice vertices and root-search points evaluated
  // in batches, and the points evaluated one at a time.
  std::size_t batched_points = 0, speculative_points = 0, single_point_calls = 0;
};

/// A read-only numpy view of `rows` x `cols` values at `data` (1D if cols
/// is 0), owned by `owner`.
template <class T>
py::array view(py::handle owner, const T* data, std::size_t rows, std::size_t cols) {
  std::vector<py::ssize_t> shape = {py::ssize_t(rows)},
                           strides = {py::ssize_t(std::max<std::size_t>(cols, 1) * sizeof(T))};
  if (cols > 0) {
    shape.push_back(py::ssize_t(cols));
    strides.push_back(py::ssize_t(sizeof(T)));
  }
  py::array a(py::dtype::of<T>(), shape, strides, rows ? data : nullptr, owner);
  // Read-only: the mesh arrays are shared by the writers and the checker.
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// std::streambuf in front of the writer's file that polls for Ctrl-C every
/// few megabytes, so that writing a large mesh can be interrupted too (the
/// atomic writer then deletes its temporary file).
class Interruptible_buffer : public std::streambuf {
 public:
  explicit Interruptible_buffer(std::streambuf* sink) : sink_(sink) {}

 protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    const char ch = traits_type::to_char_type(c);
    return xsputn(&ch, 1) == 1 ? c : traits_type::eof();
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    written_ += std::size_t(n);
    if (written_ >= next_poll_) {
      next_poll_ = written_ + (std::size_t(4) << 20);
      py::gil_scoped_acquire gil;
      poll_signals();
    }
    return sink_->sputn(s, n);
  }
  int sync() override { return sink_->pubsync(); }

 private:
  std::streambuf* sink_;
  std::size_t written_ = 0;
  std::size_t next_poll_ = std::size_t(4) << 20;
};

/// Same checks as cleave3 before writing: the directory exists, the path is
/// no directory.
void check_writable(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw std::runtime_error("'" + path + "' is a directory, not a file");
  const fs::path dir = fs::path(path).parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec))
    throw std::runtime_error("cannot write '" + path + "': the directory '" + dir.string() +
                             "' does not exist");
  if (::access(dir.empty() ? "." : dir.c_str(), W_OK) != 0)
    throw std::runtime_error("cannot write '" + path + "': " + std::strerror(errno));
}

/// Writes `mesh` to `path`, format by extension exactly as cleave3 -o does
/// (LC::IO::write_mesh_files, with cleave3's --ascii); returns the files
/// written (TetGen: .node and .ele; .vtm: its two .vtu blocks and itself).
std::vector<std::string> write_mesh(const Mesh& mesh, const std::string& path, bool ascii,
                                    const std::string& vtu_compression) {
  if (LC::IO::mesh_file_format(path) == LC::IO::Mesh_file_format::unknown)
    throw std::invalid_argument(
        "unknown output format '" + path +
        "' (use .mesh, .meshb, .vtu, .vtm, .msh, .node or .ele; write_surfaces(dir) for OFF surfaces)");
  LC::IO::Mesh_output_options options;
  options.ascii = ascii;
  // The choices of cleave3 --vtu-compression.
  if (vtu_compression == "zlib")
    options.vtu_binary = CGAL::IO::VTU_encoding::zlib;
  else if (vtu_compression == "zlib-fast")
    options.vtu_binary = CGAL::IO::VTU_encoding::zlib_fast;
  else if (vtu_compression == "none")
    options.vtu_binary = CGAL::IO::VTU_encoding::raw;
  else
    throw std::invalid_argument("vtu_compression must be 'none', 'zlib' or 'zlib-fast', not '" +
                                vtu_compression + "'");
  for (const auto& f : LC::IO::mesh_output_files(path)) check_writable(f);
  return LC::IO::write_mesh_files(
      path, mesh, options, [](const std::string& file, const std::function<bool(std::ostream&)>& writer) {
        LC::IO::write_file_atomically(file, [&](std::ostream& os) {
          Interruptible_buffer buffer(os.rdbuf());
          std::ostream out(&buffer);
          if (!writer(out) || !out.flush())
            throw std::runtime_error("cannot write '" + file + "' (writer failed)");
        });
      });
}

py::list to_list(const std::vector<std::string>& v) {
  py::list l;
  for (const auto& s : v) l.append(s);
  return l;
}

std::string fspath(py::handle p) { return py::str(py::module_::import("os").attr("fspath")(p)); }

py::dict statistics_dict(const LC::Cleaving_statistics& s) {
  py::dict d;
  d["lattice_cells"] = py::make_tuple(s.lattice_cells[0], s.lattice_cells[1], s.lattice_cells[2]);
  d["lattice_spacing"] = py::make_tuple(s.lattice_spacing[0], s.lattice_spacing[1], s.lattice_spacing[2]);
  d["lattice_vertices"] = s.lattice_vertices;
  d["lattice_tetrahedra"] = s.lattice_tetrahedra;
  d["cut_tetrahedra"] = s.cut_tetrahedra;
  d["cuts"] = s.cuts;
  d["triples"] = s.triples;
  d["quadruples"] = s.quadruples;
  d["warps"] = s.warps;
  d["octree_levels"] = s.octree_levels;
  d["seconds_labels"] = s.seconds_labels;
  d["seconds_band"] = s.seconds_band;
  d["seconds_interfaces"] = s.seconds_interfaces;
  d["seconds_snap_warp"] = s.seconds_snap_warp;
  d["seconds_grading"] = s.seconds_grading;
  d["seconds_stencil"] = s.seconds_stencil;
  d["seconds_total"] = s.seconds_total;
  return d;
}

py::dict statistics_dict(const Py_mesh& m) {
  py::dict d = statistics_dict(m.stats);
  if (m.batched_points > 0) {
    d["implicit_lattice_points"] = m.batched_points;
    d["implicit_root_search_points"] = m.speculative_points;
    d["implicit_single_point_calls"] = m.single_point_calls;
  }
  return d;
}

// ------------------------------------------------------------ label arrays

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

std::array<std::size_t, 3> dims_of(const py::array& a, const std::string& what) {
  if (a.ndim() != 3)
    raise(PyExc_ValueError, what + " must be a 3D array indexed [x, y, z], got shape " + shape_text(a));
  std::array<std::size_t, 3> d{};
  for (int i = 0; i < 3; ++i) {
    d[std::size_t(i)] = std::size_t(a.shape(i));
    if (d[std::size_t(i)] == 0) raise(PyExc_ValueError, what + " is empty (shape " + shape_text(a) + ")");
  }
  return d;
}

/// Copies a 3D array of any strides into x-fastest order, converting with
/// `convert` (which may throw).
template <class T, class Out, class Convert>
void copy_x_fastest(const py::array& a, std::vector<Out>& out, Convert&& convert) {
  const auto* base = static_cast<const char*>(a.data());
  const std::size_t nx = std::size_t(a.shape(0)), ny = std::size_t(a.shape(1)), nz = std::size_t(a.shape(2));
  const py::ssize_t sx = a.strides(0), sy = a.strides(1), sz = a.strides(2);
  out.resize(nx * ny * nz);
  std::size_t v = 0;
  for (std::size_t k = 0; k < nz; ++k)
    for (std::size_t j = 0; j < ny; ++j) {
      const char* row = base + py::ssize_t(k) * sz + py::ssize_t(j) * sy;
      for (std::size_t i = 0; i < nx; ++i) {
        T x;
        std::memcpy(&x, row + py::ssize_t(i) * sx, sizeof(T));
        out[v++] = convert(x);
      }
    }
}

/// What the label domain is built from: the caller's buffer when it is
/// already x-fastest with a supported integer type, else an int32 copy.
struct Label_source {
  py::array held;  // keeps the caller's buffer alive
  const void* data = nullptr;
  char kind = 'i';  // 'i' int32 copy, or numpy dtype char of `held`
  std::vector<std::int32_t> copy;
};

template <class T>
std::int32_t checked_label(T x) {
  if constexpr (std::is_floating_point<T>::value) {
    if (!(x == std::floor(x)) || !std::isfinite(x)) {
      std::ostringstream s;
      s << "labels: value " << x << " is not an integer (labels are material ids; a float array is accepted "
        << "only when every value is an integer)";
      throw std::invalid_argument(s.str());
    }
  }
  if constexpr (!std::is_same<T, bool>::value) {
    if (double(x) < double(std::numeric_limits<std::int32_t>::min()) ||
        double(x) > double(std::numeric_limits<std::int32_t>::max()))
      throw std::invalid_argument("labels: value " + std::to_string(double(x)) + " does not fit in int32");
  }
  return std::int32_t(x);
}

Label_source label_source(py::array a, std::array<std::size_t, 3>& dims) {
  dims = dims_of(a, "labels");
  Label_source src;
  const py::dtype dt = a.dtype();
  const char kind = dt.kind();
  const std::size_t item = std::size_t(dt.itemsize());
  if (kind == 'f') {
    // Warned about in Python (lattice_cleaving/__init__.py) once accepted.
  } else if (kind != 'i' && kind != 'u') {
    raise(PyExc_TypeError, "labels must be an integer array (or floats holding integers), got dtype " +
                               std::string(py::str(py::handle(dt))));
  }
  const bool native = dt.attr("isnative").cast<bool>();
  const bool f_contiguous = (a.flags() & py::array::f_style) != 0;
  if (native && f_contiguous && (kind == 'i' || kind == 'u') && item <= 4) {
    src.held = a;
    src.data = a.data();
    src.kind = dt.char_();
    return src;
  }
  if (!native) a = py::array(a.attr("astype")(dt.attr("newbyteorder")("=")));
  const char c = a.dtype().char_();
  translating(PyExc_RuntimeError, [&] {
    py::gil_scoped_release nogil;
    auto conv = [](auto x) { return checked_label(x); };
    switch (c) {
      case 'b':
        copy_x_fastest<std::int8_t>(a, src.copy, conv);
        break;
      case 'B':
        copy_x_fastest<std::uint8_t>(a, src.copy, conv);
        break;
      case 'h':
        copy_x_fastest<std::int16_t>(a, src.copy, conv);
        break;
      case 'H':
        copy_x_fastest<std::uint16_t>(a, src.copy, conv);
        break;
      case 'i':
        copy_x_fastest<std::int32_t>(a, src.copy, conv);
        break;
      case 'I':
        copy_x_fastest<std::uint32_t>(a, src.copy, conv);
        break;
      case 'l':
      case 'q':
        copy_x_fastest<std::int64_t>(a, src.copy, conv);
        break;
      case 'L':
      case 'Q':
        copy_x_fastest<std::uint64_t>(a, src.copy, conv);
        break;
      case 'e':
        throw std::invalid_argument("labels: float16 is not supported (use an integer array)");
      case 'f':
        copy_x_fastest<float>(a, src.copy, conv);
        break;
      case 'd':
        copy_x_fastest<double>(a, src.copy, conv);
        break;
      case 'g':
        copy_x_fastest<long double>(a, src.copy, conv);
        break;
      default:
        throw std::invalid_argument(std::string("labels: unsupported dtype '") + c + "'");
    }
  });
  src.data = src.copy.data();
  src.kind = 'i';
  return src;
}

std::array<double, 3> triple(py::handle v, const char* what) {
  std::array<double, 3> r{};
  py::sequence s;
  try {
    s = py::reinterpret_borrow<py::sequence>(py::module_::import("builtins").attr("tuple")(v));
  } catch (py::error_already_set&) {
    raise(PyExc_TypeError, std::string(what) + " must be a sequence of three numbers");
  }
  if (s.size() != 3) raise(PyExc_ValueError, std::string(what) + " must have three values (x, y, z)");
  for (std::size_t i = 0; i < 3; ++i) r[i] = as_double(what, s[i]);
  return r;
}

using Image_domain = CGAL::Labeled_image_cleaving_domain_3<K>;

/// The label domain's own options (not criteria): `label_indicators` as
/// cleave3 --label-indicators (default faithful) and `indicator_sharpness`.
struct Image_options {
  LC::Label_indicators indicators = LC::Label_indicators::faithful;
  double sharpness = 0;  // 0: the domain's default
};

Image_options image_options(py::object label_indicators, py::object sharpness) {
  Image_options o;
  if (!label_indicators.is_none()) {
    if (!py::isinstance<py::str>(label_indicators))
      raise(PyExc_TypeError, "label_indicators must be a string (faithful, bspline1, bspline2 or bspline3)");
    const std::string name = label_indicators.cast<std::string>();
    o.indicators = translating(PyExc_RuntimeError, [&] { return LC::label_indicators_from_string(name); });
  }
  if (!sharpness.is_none()) o.sharpness = as_double("indicator_sharpness", sharpness);
  return o;
}

template <class T>
std::unique_ptr<Image_domain> make_image_domain(const T* data, const std::array<std::size_t, 3>& dims,
                                                const std::array<double, 3>& spacing,
                                                const std::array<double, 3>& origin, const Image_options& o) {
  namespace P = CGAL::parameters;
  if (o.sharpness != 0)
    return std::make_unique<Image_domain>(data, dims, spacing, origin, P::indicators = o.indicators,
                                          P::indicator_sharpness = o.sharpness);
  return std::make_unique<Image_domain>(data, dims, spacing, origin, P::indicators = o.indicators);
}

std::unique_ptr<Image_domain> image_domain(const Label_source& src, const std::array<std::size_t, 3>& dims,
                                           const std::array<double, 3>& spacing,
                                           const std::array<double, 3>& origin, const Image_options& o) {
  switch (src.kind) {
    case 'b':
      return make_image_domain(static_cast<const std::int8_t*>(src.data), dims, spacing, origin, o);
    case 'B':
      return make_image_domain(static_cast<const std::uint8_t*>(src.data), dims, spacing, origin, o);
    case 'h':
      return make_image_domain(static_cast<const std::int16_t*>(src.data), dims, spacing, origin, o);
    case 'H':
      return make_image_domain(static_cast<const std::uint16_t*>(src.data), dims, spacing, origin, o);
    case 'I':
      return make_image_domain(static_cast<const std::uint32_t*>(src.data), dims, spacing, origin, o);
    default:
      return make_image_domain(static_cast<const std::int32_t*>(src.data), dims, spacing, origin, o);
  }
}

/// Meshes with the GIL released. `context` (e.g. the input file, as cleave3
/// does) prefixes the library's messages.
template <class Domain>
std::shared_ptr<Py_mesh> run_mesher(const Domain& domain, const Mesher_setup& setup,
                                    const std::string& context = std::string()) {
  auto result = std::make_shared<Py_mesh>();
  const std::string prefix = context.empty() ? context : context + ": ";
  translating(PyExc_RuntimeError, [&] {
    py::gil_scoped_release nogil;
    try {
      namespace np = CGAL::parameters;
      // sliver_pass=False: the mesh as cleaved (improve_quality = false).
      result->mesh = setup.sliver_pass
                         ? CGAL::make_cleaved_mesh_3(domain, setup.criteria, np::threads = setup.run.threads,
                                                     np::progress = setup.run.progress,
                                                     np::memory_limit = setup.run.memory_limit,
                                                     np::statistics = &result->stats)
                         : CGAL::make_cleaved_mesh_3(
                               domain, setup.criteria, np::threads = setup.run.threads,
                               np::progress = setup.run.progress, np::memory_limit = setup.run.memory_limit,
                               np::statistics = &result->stats, np::improve_quality = false);
    } catch (const std::length_error& e) {
      throw std::length_error(prefix + e.what());
    } catch (const std::logic_error& e) {
      throw std::invalid_argument(prefix + e.what());
    } catch (const std::bad_alloc&) {
      throw std::length_error(prefix + "out of memory (try a larger cell_size)");
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(prefix + e.what());
    }
  });
  return result;
}

std::shared_ptr<Py_mesh> mesh_labels(py::array labels, py::object spacing, py::object origin,
                                     py::object label_indicators, py::object indicator_sharpness,
                                     py::object progress, const py::kwargs& kw) {
  const auto setup = make_criteria(kw, std::move(progress));
  const Image_options options = image_options(label_indicators, indicator_sharpness);
  const auto sp = triple(spacing, "spacing"), org = triple(origin, "origin");
  std::array<std::size_t, 3> dims{};
  const Label_source src = label_source(labels, dims);
  std::unique_ptr<Image_domain> domain;
  translating(PyExc_RuntimeError, [&] {
    py::gil_scoped_release nogil;
    domain = image_domain(src, dims, sp, org, options);
  });
  if (domain->number_of_materials() < 2)
    raise(PyExc_ValueError, "labels: a single label (" + std::to_string(domain->material_label(0)) +
                                ") in all " + std::to_string(dims[0] * dims[1] * dims[2]) +
                                " voxels: nothing to mesh (at least two labels are needed)");
  return run_mesher(*domain, setup);
}

py::tuple read_image(py::object path_object) {
  const std::string path = fspath(path_object);
  auto image = std::make_unique<LC::Label_image>();
  translating(PyExc_OSError, [&] {
    py::gil_scoped_release nogil;
    *image = LC::read_label_image(path);
  });
  if (!image->warning.empty())
    py::module_::import("warnings")
        .attr("warn")(path + ": " + image->warning, py::module_::import("builtins").attr("UserWarning"), 2);
  const auto d = image->dims;
  const auto spacing = py::make_tuple(image->spacing[0], image->spacing[1], image->spacing[2]);
  const auto origin = py::make_tuple(image->origin[0], image->origin[1], image->origin[2]);
  // x fastest in memory = Fortran order for an array indexed [x, y, z]; the
  // capsule owns the labels, so there is no copy.
  auto* labels = new std::vector<std::int32_t>(std::move(image->labels));
  py::capsule owner(labels, [](void* p) { delete static_cast<std::vector<std::int32_t>*>(p); });
  const py::ssize_t s = sizeof(std::int32_t);
  py::array_t<std::int32_t> a({py::ssize_t(d[0]), py::ssize_t(d[1]), py::ssize_t(d[2])},
                              {s, s * py::ssize_t(d[0]), s * py::ssize_t(d[0] * d[1])}, labels->data(),
                              owner);
  return py::make_tuple(a, spacing, origin);
}

std::shared_ptr<Py_mesh> mesh_file(py::object path_object, py::object label_indicators,
                                   py::object indicator_sharpness, py::object progress,
                                   const py::kwargs& kw) {
  const auto setup = make_criteria(kw, std::move(progress));
  const Image_options options = image_options(label_indicators, indicator_sharpness);
  const std::string path = fspath(path_object);
  auto image = std::make_unique<LC::Label_image>();
  translating(PyExc_OSError, [&] {
    py::gil_scoped_release nogil;
    *image = LC::read_label_image(path);
  });
  if (!image->warning.empty())
    py::module_::import("warnings")
        .attr("warn")(path + ": " + image->warning, py::module_::import("builtins").attr("UserWarning"), 2);
  const std::size_t voxels = image->number_of_voxels();
  std::unique_ptr<Image_domain> domain;
  translating(PyExc_RuntimeError, [&] {
    py::gil_scoped_release nogil;
    domain = make_image_domain(image->labels.data(), image->dims, image->spacing, image->origin, options);
    image.reset();
  });
  if (domain->number_of_materials() < 2)
    raise(PyExc_ValueError, path + ": a single label (" + std::to_string(domain->material_label(0)) +
                                ") in all " + std::to_string(voxels) +
                                " voxels: nothing to mesh (at least two labels are needed)");
  return run_mesher(*domain, setup, path);
}

// --------------------------------------------------------- indicator arrays

std::shared_ptr<Py_mesh> mesh_indicators(py::sequence arrays, py::object spacing, py::object origin,
                                         py::object labels, py::object progress, const py::kwargs& kw) {
  const auto setup = make_criteria(kw, std::move(progress));
  const auto sp = triple(spacing, "spacing"), org = triple(origin, "origin");
  if (arrays.size() < 2)
    raise(PyExc_ValueError, "mesh_indicators: give one indicator array per material, at least two (got " +
                                std::to_string(arrays.size()) + ")");
  std::vector<int> label_values;
  if (!labels.is_none()) {
    for (auto l : py::reinterpret_borrow<py::sequence>(labels)) label_values.push_back(l.cast<int>());
    if (label_values.size() != arrays.size())
      raise(PyExc_ValueError, "mesh_indicators: " + std::to_string(label_values.size()) + " labels for " +
                                  std::to_string(arrays.size()) + " arrays");
  } else {
    for (std::size_t m = 0; m < arrays.size(); ++m) label_values.push_back(int(m) + 1);  // as cleave3 -I
  }
  std::vector<LC::Scalar_image> volumes(arrays.size());
  std::vector<std::string> names;
  std::array<std::size_t, 3> dims0{};
  for (std::size_t m = 0; m < arrays.size(); ++m) {
    py::array a = py::array::ensure(arrays[m]);
    if (!a) raise(PyExc_TypeError, "mesh_indicators: item " + std::to_string(m) + " is not an array");
    const std::string name = "indicator array " + std::to_string(m);
    const auto d = dims_of(a, name);
    if (m == 0) dims0 = d;
    if (d != dims0)
      raise(PyExc_ValueError, name + " has shape " + shape_text(a) + ", indicator array 0 has (" +
                                  std::to_string(dims0[0]) + ", " + std::to_string(dims0[1]) + ", " +
                                  std::to_string(dims0[2]) + ")");
    const char k = a.dtype().kind();
    if (k != 'f' && k != 'i' && k != 'u') raise(PyExc_TypeError, name + " must hold numbers");
    py::array_t<float, py::array::forcecast> f(a);  // float32, as the file reader stores them
    LC::Scalar_image& im = volumes[m];
    im.dims = d;
    im.spacing = sp;
    im.origin = org;
    copy_x_fastest<float>(f, im.values, [](float x) { return x; });
    names.push_back(name);
  }
  std::unique_ptr<CGAL::Indicator_volumes_cleaving_domain_3<K>> domain;
  translating(PyExc_RuntimeError, [&] {
    py::gil_scoped_release nogil;
    domain = std::make_unique<CGAL::Indicator_volumes_cleaving_domain_3<K>>(volumes, names, label_values);
    volumes.clear();
  });
  return run_mesher(*domain, setup);
}

// --------------------------------------------------------- implicit functions

/// A CleavingDomain_3 of Python indicator functions that are vectorised
/// (`f(points (n, 3)) -> (n,)`). The library asks one point at a time; this
/// domain answers almost all of the questions from values computed in
/// batches before meshing:
///  1. every vertex of the lattice make_cleaved_mesh_3 will build (the
///     labelling pass and the triple / quadruple systems read the
///     indicators there);
///  2. the root search along every cut lattice edge: the same Illinois
///     iteration as Interface_oracle::cut_parameter, run on all cut edges
///     at once, one batch per iteration, so the points the oracle will ask
///     for are known and evaluated in advance;
///  3. anything else (cuts re-solved after vertices moved in the warp
///     phases) is one call per function with a (1, 3) array.
/// A cache hit is a bit-identical point, so the mesh is the one per-point
/// evaluation would give (provided the functions give a point the same
/// value in any batch).
class Batched_functions_domain {
 public:
  using Geom_traits = K;
  using FT = K::FT;
  using Point_3 = K::Point_3;
  using Iso_cuboid_3 = K::Iso_cuboid_3;

  Batched_functions_domain(std::vector<Py_callable> functions, const Iso_cuboid_3& box,
                           std::vector<int> labels)
      : functions_(std::move(functions)), box_(box), labels_(std::move(labels)) {}

  int number_of_materials() const { return int(functions_.size()); }
  int material_label(int m) const { return labels_[std::size_t(m)]; }
  const Iso_cuboid_3& bbox() const { return box_; }
  double sampling_step() const { return 0.0; }

  /// Evaluates every function at every vertex of the lattice of cell size
  /// h on this box (GIL held). `batch` points per call.
  void evaluate_lattice(double h, bool adaptive, std::size_t batch) {
    namespace I = LC::internal;
    const I::Vec3 lo{box_.xmin(), box_.ymin(), box_.zmin()}, hi{box_.xmax(), box_.ymax(), box_.zmax()};
    // The adaptive octree's fine lattice has its cell counts aligned to
    // blocks (make_cleaved_mesh_3.h): evaluate that one.
    if (adaptive) {
      const auto n = I::Octree_lattice_3::fine_cells(lo, hi, h, I::octree_alignment);
      lattice_ = std::make_unique<I::BCC_lattice_3>(lo, hi, std::array<std::uint64_t, 3>{n[0], n[1], n[2]});
    } else {
      lattice_ = std::make_unique<I::BCC_lattice_3>(lo, hi, h);
    }
    const std::size_t nv = std::size_t(lattice_->number_of_vertices()), nf = functions_.size();
    values_.assign(nv * nf, 0.0);
    py::array_t<double> points({py::ssize_t(std::min(batch, nv)), py::ssize_t(3)});
    for (std::size_t begin = 0; begin < nv; begin += batch) {
      const std::size_t n = std::min(batch, nv - begin);
      if (n != std::size_t(points.shape(0))) points = py::array_t<double>({py::ssize_t(n), py::ssize_t(3)});
      auto P = points.mutable_unchecked<2>();
      for (std::size_t i = 0; i < n; ++i) {
        const I::Vec3 p = lattice_->position(I::Vertex_id(begin + i));
        for (int a = 0; a < 3; ++a) P(py::ssize_t(i), a) = p[std::size_t(a)];
      }
      for (std::size_t m = 0; m < nf; ++m) {
        const auto v = call(m, points, n);
        for (std::size_t i = 0; i < n; ++i) values_[(begin + i) * nf + m] = v(py::ssize_t(i));
      }
      poll_signals();
    }
    batched_points_ = nv;
    speculate_cuts(batch);
  }

  /// Step 2 above: the cut searches of all cut lattice edges in lockstep.
  void speculate_cuts(std::size_t batch) {
    namespace I = LC::internal;
    // The oracle's own Vec3 arithmetic, so that the points are bit-identical.
    using I::operator+;
    using I::operator-;
    using I::operator*;
    const I::BCC_lattice_3& L = *lattice_;
    const std::size_t nv = std::size_t(L.number_of_vertices()), nf = functions_.size();
    std::vector<std::uint16_t> label(nv);
    for (std::size_t v = 0; v < nv; ++v) {
      const double* x = &values_[v * nf];
      std::size_t best = 0;
      for (std::size_t m = 1; m < nf; ++m)
        if (x[m] > x[best]) best = m;
      label[v] = std::uint16_t(best);
    }
    // Cut edges (lower lattice id first, as the band stores them).
    std::vector<std::pair<I::Vertex_id, I::Vertex_id>> edges;
    for (std::uint64_t t = 0; t < L.number_of_tetrahedra(); ++t) {
      const auto tv = L.tetrahedron(t);
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j)
          if (label[tv[std::size_t(i)]] != label[tv[std::size_t(j)]])
            edges.emplace_back(std::min(tv[std::size_t(i)], tv[std::size_t(j)]),
                               std::max(tv[std::size_t(i)], tv[std::size_t(j)]));
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    struct Search {
      I::Vec3 p0, d;
      int a, b, side;
      double lo, hi, glo, ghi, s;
    };
    std::vector<Search> active;
    for (const auto& e : edges) {
      Search q;
      q.p0 = L.position(e.first);
      q.d = L.position(e.second) - q.p0;
      q.a = label[e.first];
      q.b = label[e.second];
      q.glo = values_[e.first * nf + std::size_t(q.a)] - values_[e.first * nf + std::size_t(q.b)];
      q.ghi = values_[e.second * nf + std::size_t(q.a)] - values_[e.second * nf + std::size_t(q.b)];
      if (!(q.glo > 0) || !(q.ghi < 0)) continue;  // the search stops at an end: nothing to ask
      q.lo = 0;
      q.hi = 1;
      q.side = 0;
      active.push_back(q);
    }
    std::vector<I::Vec3> points;
    for (int it = 0; it < 40 && !active.empty(); ++it) {
      points.clear();
      for (Search& q : active) {
        q.s = (q.lo * q.ghi - q.hi * q.glo) / (q.ghi - q.glo);
        if (!(q.s > q.lo && q.s < q.hi)) q.s = 0.5 * (q.lo + q.hi);
        points.push_back(q.p0 + q.s * q.d);
      }
      const std::size_t first = extra_values_.size() / nf;
      evaluate_points(points, batch);
      std::size_t kept = 0;
      for (std::size_t i = 0; i < active.size(); ++i) {
        Search q = active[i];
        const double* x = &extra_values_[(first + i) * nf];
        const double gs = x[q.a] - x[q.b];
        if (gs == 0 || q.hi - q.lo < 1e-7) continue;
        if (gs > 0) {
          q.lo = q.s;
          q.glo = gs;
          if (q.side == 1) q.ghi *= 0.5;
          q.side = 1;
        } else {
          q.hi = q.s;
          q.ghi = gs;
          if (q.side == -1) q.glo *= 0.5;
          q.side = -1;
        }
        if (q.hi - q.lo < 1e-7) continue;
        active[kept++] = q;
      }
      active.resize(kept);
    }
  }

  /// Evaluates all functions at `points` in batches and caches the values.
  void evaluate_points(const std::vector<LC::internal::Vec3>& pts, std::size_t batch) {
    const std::size_t nf = functions_.size();
    for (std::size_t begin = 0; begin < pts.size(); begin += batch) {
      const std::size_t n = std::min(batch, pts.size() - begin);
      py::array_t<double> points({py::ssize_t(n), py::ssize_t(3)});
      auto P = points.mutable_unchecked<2>();
      const std::size_t base = extra_values_.size() / nf;
      for (std::size_t i = 0; i < n; ++i) {
        const auto& p = pts[begin + i];
        for (int a = 0; a < 3; ++a) P(py::ssize_t(i), a) = p[std::size_t(a)];
        extra_index_.emplace(Key{{bits(p[0]), bits(p[1]), bits(p[2])}}, base + i);
      }
      extra_values_.resize(extra_values_.size() + n * nf);
      for (std::size_t m = 0; m < nf; ++m) {
        const auto v = call(m, points, n);
        for (std::size_t i = 0; i < n; ++i) extra_values_[(base + i) * nf + m] = v(py::ssize_t(i));
      }
      speculative_points_ += n;
      poll_signals();
    }
  }

  double indicator(int m, const Point_3& p) const {
    double v;
    indicators(p, &m, 1, &v);
    return v;
  }

  void indicators(const Point_3& p, const int* materials, int n, double* out) const {
    const double* cached = lookup(p);
    if (!cached) {
      const auto it = extra_index_.find(Key{{bits(p.x()), bits(p.y()), bits(p.z())}});
      if (it != extra_index_.end()) cached = &extra_values_[it->second * functions_.size()];
    }
    if (cached) {
      for (int i = 0; i < n; ++i) out[i] = cached[materials[i]];
      return;
    }
    py::gil_scoped_acquire gil;
    poll_signals();
    ++single_point_calls_;
    py::array_t<double> points({py::ssize_t(1), py::ssize_t(3)});
    auto P = points.mutable_unchecked<2>();
    P(0, 0) = p.x();
    P(0, 1) = p.y();
    P(0, 2) = p.z();
    for (int i = 0; i < n; ++i) out[i] = call(std::size_t(materials[i]), points, 1)(0);
  }

  int material_at(const Point_3& p) const {
    std::vector<int> all(functions_.size());
    for (std::size_t m = 0; m < all.size(); ++m) all[m] = int(m);
    double local[16];
    std::vector<double> heap;
    double* v = local;
    if (all.size() > 16) {
      heap.resize(all.size());
      v = heap.data();
    }
    indicators(p, all.data(), int(all.size()), v);
    int best = 0;
    for (int m = 1; m < int(all.size()); ++m)
      if (v[m] > v[best]) best = m;
    return best;
  }

  std::size_t batched_points() const { return batched_points_; }
  std::size_t speculative_points() const { return speculative_points_; }
  std::size_t single_point_calls() const { return single_point_calls_; }

 private:
  /// Calls function m on `points` (GIL held) and checks its answer.
  py::detail::unchecked_reference<double, 1> call(std::size_t m, const py::array_t<double>& points,
                                                  std::size_t n) const {
    py::object r = functions_[m].get()(points);
    result_ = py::array_t<double, py::array::forcecast>::ensure(r);
    if (!result_ || result_.ndim() != 1 || std::size_t(result_.shape(0)) != n) {
      std::string got = result_ ? shape_text(result_) : std::string(py::str(py::type::of(r)));
      raise(PyExc_ValueError, "mesh_implicit: function " + std::to_string(m) + " returned " + got + " for " +
                                  std::to_string(n) +
                                  " points; it must return an array of shape (n,) for an (n, 3) array");
    }
    auto v = result_.unchecked<1>();
    for (py::ssize_t i = 0; i < py::ssize_t(n); ++i)
      if (!std::isfinite(v(i))) {
        auto P = points.unchecked<2>();
        std::ostringstream s;
        s << "mesh_implicit: function " << m << " returned " << v(i) << " at (" << P(i, 0) << ", " << P(i, 1)
          << ", " << P(i, 2) << ")";
        raise(PyExc_ValueError, s.str());
      }
    return v;
  }

  /// The cached values at p if p is (bit for bit) a lattice vertex.
  const double* lookup(const Point_3& p) const {
    if (!lattice_) return nullptr;
    namespace I = LC::internal;
    const auto& lo = lattice_->lo();
    const auto& h = lattice_->spacing();
    const auto& n = lattice_->cells();
    const double q[3] = {p.x(), p.y(), p.z()};
    std::int64_t c[3];
    for (int a = 0; a < 3; ++a) {
      const double t = std::round((q[a] - lo[std::size_t(a)]) / (0.5 * h[std::size_t(a)]));
      if (!(t >= 0 && t <= 2.0 * double(n[std::size_t(a)]))) return nullptr;
      c[a] = std::int64_t(t);
    }
    const int odd = int(c[0] & 1) + int(c[1] & 1) + int(c[2] & 1);
    I::Vertex_id v = 0;
    if (odd == 0) {
      v = lattice_->primal(std::uint64_t(c[0] / 2), std::uint64_t(c[1] / 2), std::uint64_t(c[2] / 2));
    } else if (odd == 3) {
      v = lattice_->dual(std::uint64_t(c[0] / 2), std::uint64_t(c[1] / 2), std::uint64_t(c[2] / 2));
    } else if (odd == 2) {
      int a = 0;
      while (c[a] & 1) ++a;  // the even axis: the vertex is a boundary face centre on it
      const int s = c[a] == 0 ? 0 : (c[a] == 2 * std::int64_t(n[std::size_t(a)]) ? 1 : -1);
      if (s < 0) return nullptr;
      v = lattice_->boundary_centre(a, s, std::uint64_t(c[(a + 1) % 3] / 2),
                                    std::uint64_t(c[(a + 2) % 3] / 2));
    } else {
      return nullptr;
    }
    const I::Vec3 x = lattice_->position(v);
    if (x[0] != q[0] || x[1] != q[1] || x[2] != q[2]) return nullptr;
    return &values_[std::size_t(v) * functions_.size()];
  }

  using Key = std::array<std::uint64_t, 3>;
  struct Key_hash {
    std::size_t operator()(const Key& k) const {
      return std::size_t((k[0] * 0x9E3779B97F4A7C15ull) ^ (k[1] * 0xC2B2AE3D27D4EB4Full) ^
                         (k[2] + (k[2] >> 29)));
    }
  };
  static std::uint64_t bits(double x) {
    std::uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    return u;
  }

  std::vector<Py_callable> functions_;
  Iso_cuboid_3 box_;
  std::vector<int> labels_;
  std::unique_ptr<LC::internal::BCC_lattice_3> lattice_;
  std::vector<double> values_;                                  // values_[v * nf + m]
  std::unordered_map<Key, std::size_t, Key_hash> extra_index_;  // point -> row of extra_values_
  std::vector<double> extra_values_;
  std::size_t speculative_points_ = 0;
  std::size_t batched_points_ = 0;
  mutable std::size_t single_point_calls_ = 0;
  mutable py::array_t<double> result_;  // keeps the last answer alive while it is read (GIL held)
};

std::shared_ptr<Py_mesh> mesh_implicit(py::sequence functions, py::object bbox, py::object labels,
                                       std::size_t batch_size, py::object progress, const py::kwargs& kw) {
  const auto setup = make_criteria(kw, std::move(progress));
  if (functions.size() < 2)
    raise(PyExc_ValueError, "mesh_implicit: give one indicator function per material, at least two");
  std::vector<Py_callable> fs;
  for (auto f : functions) {
    if (!PyCallable_Check(f.ptr())) raise(PyExc_TypeError, "mesh_implicit: every function must be callable");
    fs.emplace_back(py::reinterpret_borrow<py::object>(f));
  }
  py::sequence b = py::reinterpret_borrow<py::sequence>(py::module_::import("builtins").attr("tuple")(bbox));
  if (b.size() != 2)
    raise(PyExc_ValueError, "mesh_implicit: bbox must be ((xmin, ymin, zmin), (xmax, ymax, zmax))");
  const auto lo = triple(b[0], "bbox[0]"), hi = triple(b[1], "bbox[1]");
  for (int a = 0; a < 3; ++a)
    if (!(hi[std::size_t(a)] > lo[std::size_t(a)]))
      raise(PyExc_ValueError,
            "mesh_implicit: the bounding box is empty or flat on axis " + std::to_string(a));
  std::vector<int> label_values;
  if (!labels.is_none()) {
    for (auto l : py::reinterpret_borrow<py::sequence>(labels)) label_values.push_back(l.cast<int>());
    if (label_values.size() != fs.size())
      raise(PyExc_ValueError, "mesh_implicit: " + std::to_string(label_values.size()) + " labels for " +
                                  std::to_string(fs.size()) + " functions");
  } else {
    for (std::size_t m = 0; m < fs.size(); ++m) label_values.push_back(int(m));
  }
  if (!(setup.criteria.cell_size() > 0))
    raise(PyExc_ValueError,
          "mesh_implicit: give cell_size (implicit functions have no natural sampling step)");
  if (batch_size < 1) raise(PyExc_ValueError, "mesh_implicit: batch_size must be positive");
  Batched_functions_domain domain(std::move(fs), K::Iso_cuboid_3(lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]),
                                  std::move(label_values));
  // Same size check as make_cleaved_mesh_3 before evaluating anything: an
  // empty run with the real criteria on a stand-in domain of the same box.
  translating(PyExc_RuntimeError, [&] {
    const double cells = [&] {
      double c = 1;
      for (int a = 0; a < 3; ++a)
        c *= std::ceil((hi[std::size_t(a)] - lo[std::size_t(a)]) / setup.criteria.cell_size()) + 1;
      return c;
    }();
    if (!(2.2 * cells <= double(setup.criteria.max_lattice_vertices())))
      throw std::length_error("mesh_implicit: cell size " + std::to_string(setup.criteria.cell_size()) +
                              " is too small: the lattice would have about " +
                              std::to_string(std::llround(2.2 * cells / 1e6)) + " million vertices");
  });
  domain.evaluate_lattice(setup.criteria.cell_size(), setup.criteria.grading(), batch_size);
  auto result = run_mesher(domain, setup);
  result->batched_points = domain.batched_points();
  result->speculative_points = domain.speculative_points();
  result->single_point_calls = domain.single_point_calls();
  return result;
}

// ------------------------------------------------------------- checking

LC::Mesh_check_report check(const Mesh& mesh, bool open_boundary) {
  LC::Mesh_check_options options;
  options.boundary_triangles_close_faces = open_boundary;
  py::gil_scoped_release nogil;
  return LC::check_mesh(mesh, options);
}

}  // namespace

/// The benchmark baseline (python/benchmark_overhead.py): mesh_file's work
/// done in C++ alone (read, domain, make_cleaved_mesh_3; no progress hook,
/// no Python object), timed with steady_clock. Returns (seconds, tetrahedra).
py::tuple mesh_file_cpp_seconds(py::object path_object, const py::kwargs& kw) {
  const Mesher_arguments arguments = criteria_parameters(kw);
  const CGAL::Cleaving_criteria_3<K> criteria = criteria_of(arguments.p);
  const std::string path = fspath(path_object);
  double seconds = 0;
  std::size_t tets = 0;
  translating(PyExc_RuntimeError, [&] {
    py::gil_scoped_release nogil;
    const auto t0 = std::chrono::steady_clock::now();
    {
      const LC::Label_image image = LC::read_label_image(path);
      const Image_domain domain(image);
      tets = CGAL::make_cleaved_mesh_3(domain, criteria, CGAL::parameters::threads = arguments.run.threads,
                                       CGAL::parameters::memory_limit = arguments.run.memory_limit)
                 .tetrahedra.size();
    }
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  });
  return py::make_tuple(seconds, tets);
}

PYBIND11_MODULE(_core, m) {
  m.doc() =
      "Lattice Cleaving 3: multi-material tetrahedral meshes from label images, indicator volumes and "
      "implicit functions (C++ core; see doc/python.md).";
  m.attr("__version__") = LC3_VERSION_STRING;
  m.attr("criteria_keywords") = [] {
    py::list l;
    for (const char* k : criteria_keywords) l.append(k);
    return py::tuple(l);
  }();

  py::class_<Py_mesh, std::shared_ptr<Py_mesh>>(m, "Mesh", "A conforming multi-material tetrahedral mesh.")
      .def_property_readonly(
          "points",
          [](py::object self) {
            const Mesh& mesh = self.cast<Py_mesh&>().mesh;
            return view(self, reinterpret_cast<const double*>(mesh.points.data()), mesh.points.size(), 3);
          },
          "(n, 3) float64 vertex coordinates (read-only view, no copy)")
      .def_property_readonly(
          "tetrahedra",
          [](py::object self) {
            const Mesh& mesh = self.cast<Py_mesh&>().mesh;
            return view(self, mesh.tetrahedra.empty() ? nullptr : mesh.tetrahedra[0].data(),
                        mesh.tetrahedra.size(), 4);
          },
          "(m, 4) uint32 vertex indices, positively oriented (read-only view)")
      .def_property_readonly(
          "materials",
          [](py::object self) {
            const Mesh& mesh = self.cast<Py_mesh&>().mesh;
            return view(self, mesh.materials.data(), mesh.materials.size(), 0);
          },
          "(m,) int32 material label of each tetrahedron (read-only view)")
      .def_property_readonly(
          "triangles",
          [](py::object self) {
            const Mesh& mesh = self.cast<Py_mesh&>().mesh;
            return view(self, mesh.triangles.empty() ? nullptr : mesh.triangles[0].data(),
                        mesh.triangles.size(), 3);
          },
          "(k, 3) uint32 interface and boundary triangles (read-only view)")
      .def_property_readonly(
          "triangle_materials",
          [](py::object self) {
            const Mesh& mesh = self.cast<Py_mesh&>().mesh;
            return view(self, mesh.triangle_materials.empty() ? nullptr : mesh.triangle_materials[0].data(),
                        mesh.triangle_materials.size(), 2);
          },
          "(k, 2) int32 (a, b): the triangle's normal points from material a into b; b = -1 outside")
      .def_property_readonly(
          "statistics", [](const Py_mesh& self) { return statistics_dict(self); },
          "what the mesher did: lattice size, cuts, warps, seconds per stage")
      .def(
          "_check_json",
          [](const Py_mesh& self, bool open_boundary) {
            const auto report = check(self.mesh, open_boundary);
            std::ostringstream os;
            os.imbue(std::locale::classic());
            LC::write_report_json(os, report);
            return os.str();
          },
          py::arg("open_boundary") = false)
      .def(
          "dihedral_histogram",
          [](const Py_mesh& self) {
            const auto report = check(self.mesh, false);
            const auto& bins = report.histogram.bins();
            py::array_t<std::uint64_t> a(py::ssize_t(bins.size()));
            std::copy(bins.begin(), bins.end(), a.mutable_data());
            return a;
          },
          "(180,) uint64: bin b counts the dihedral angles in [b, b+1) degrees, over all six angles of "
          "every tetrahedron (the histogram of cleave3 --histogram)")
      .def(
          "write",
          [](const Py_mesh& self, py::object path, bool ascii, const std::string& vtu_compression) {
            const std::string p = fspath(path);
            return to_list(translating(PyExc_OSError, [&] {
              py::gil_scoped_release nogil;
              return write_mesh(self.mesh, p, ascii, vtu_compression);
            }));
          },
          py::arg("path"), py::kw_only(), py::arg("ascii") = false, py::arg("vtu_compression") = "none",
          "Writes the mesh, format by extension as cleave3 -o (.mesh medit text, .meshb medit binary, .vtu, "
          ".vtm (tetrahedra + interface triangles), .msh Gmsh 4.1, .node/.ele TetGen); atomic. "
          ".vtu/.vtm/.msh "
          "are binary unless ascii=True (cleave3 --ascii); vtu_compression 'none', 'zlib' or 'zlib-fast' "
          "(cleave3 --vtu-compression). Returns the files written.")
      .def(
          "write_surfaces",
          [](const Py_mesh& self, py::object directory) {
            const std::string d = fspath(directory);
            return to_list(translating(PyExc_OSError, [&] {
              py::gil_scoped_release nogil;
              return CGAL::IO::write_interface_surfaces(d, self.mesh);
            }));
          },
          py::arg("directory"),
          "Writes one OFF file per material pair into directory, as cleave3 --surfaces; returns the names.")
      .def("__len__", [](const Py_mesh& self) { return self.mesh.tetrahedra.size(); })
      .def("__repr__", [](const Py_mesh& self) {
        return "<lattice_cleaving.Mesh: " + std::to_string(self.mesh.points.size()) + " points, " +
               std::to_string(self.mesh.tetrahedra.size()) + " tetrahedra, " +
               std::to_string(self.mesh.triangles.size()) + " triangles>";
      });

  m.def("read_image", &read_image, py::arg("path"));
  m.def("_mesh_file_cpp_seconds", &mesh_file_cpp_seconds, py::arg("path"));
  m.def("mesh_labels", &mesh_labels, py::arg("labels"), py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0),
        py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0), py::kw_only(),
        py::arg("label_indicators") = py::none(), py::arg("indicator_sharpness") = py::none(),
        py::arg("progress") = py::none());
  m.def("mesh_file", &mesh_file, py::arg("path"), py::kw_only(), py::arg("label_indicators") = py::none(),
        py::arg("indicator_sharpness") = py::none(), py::arg("progress") = py::none());
  m.def("mesh_indicators", &mesh_indicators, py::arg("arrays"),
        py::arg("spacing") = py::make_tuple(1.0, 1.0, 1.0), py::arg("origin") = py::make_tuple(0.0, 0.0, 0.0),
        py::kw_only(), py::arg("labels") = py::none(), py::arg("progress") = py::none());
  m.def("mesh_implicit", &mesh_implicit, py::arg("functions"), py::arg("bbox"), py::kw_only(),
        py::arg("labels") = py::none(), py::arg("batch_size") = std::size_t(1) << 16,
        py::arg("progress") = py::none());
}
