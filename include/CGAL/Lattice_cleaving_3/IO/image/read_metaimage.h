// Copyright (c) 2026 Lattice Cleaving 3 contributors.
// SPDX-License-Identifier: MIT
//
// Reader of MetaImage (.mha with the data after the header, .mhd + .raw/.zraw)
// label images and scalar fields, into the Raw_volume of common.h.

#ifndef CGAL_LATTICE_CLEAVING_3_IO_IMAGE_READ_METAIMAGE_H
#define CGAL_LATTICE_CLEAVING_3_IO_IMAGE_READ_METAIMAGE_H

#include <CGAL/Lattice_cleaving_3/IO/image/common.h>

namespace CGAL {
namespace Lattice_cleaving_3 {
namespace internal {
namespace image_io {

inline bool metaimage_type(const std::string& t, Voxel_kind& k) {
  if (t == "MET_UCHAR")
    k = Voxel_kind::U8;
  else if (t == "MET_CHAR")
    k = Voxel_kind::I8;
  else if (t == "MET_USHORT")
    k = Voxel_kind::U16;
  else if (t == "MET_SHORT")
    k = Voxel_kind::I16;
  else if (t == "MET_UINT")
    k = Voxel_kind::U32;
  else if (t == "MET_INT")
    k = Voxel_kind::I32;
  else if (t == "MET_ULONG_LONG")
    k = Voxel_kind::U64;
  else if (t == "MET_LONG_LONG")
    k = Voxel_kind::I64;
  else if (t == "MET_FLOAT")
    k = Voxel_kind::F32;
  else if (t == "MET_DOUBLE")
    k = Voxel_kind::F64;
  else
    return false;
  return true;
}

inline bool metaimage_bool(const std::string& path, const std::string& key, const std::string& v) {
  const std::string l = lower(v);
  if (l == "true" || l == "1" || l == "yes") return true;
  if (l == "false" || l == "0" || l == "no") return false;
  fail(path, "malformed MetaImage field " + key + " = '" + v.substr(0, 40) + "' (expected True or False)");
}

/// MetaImage (ITK/VTK .mha with the data appended after the header, or .mhd
/// pointing to a .raw/.zraw file): `Key = Value` lines up to ElementDataFile.
inline Raw_volume read_metaimage(const std::string& path, const std::vector<unsigned char>& file) {
  Raw_volume vol;
  std::size_t pos = 0;
  bool have_ndims = false, have_dims = false, have_type = false, binary = true, msb = false,
       compressed = false;
  bool have_spacing = false;
  long long header_size = 0;
  std::size_t ndims = 0, channels = 1;
  std::string data_file;
  std::vector<double> spacing, element_size, offset;
  int lines = 0;
  std::string line, key, value;
  while (read_header_line(file, pos, line)) {
    ++lines;
    if (trim(line).empty()) continue;
    if (!split_header_field(line, "=", key, value)) {
      if (lines == 1) fail(path, "not a MetaImage file (the first line is not 'Key = Value')");
      fail(path, "malformed MetaImage header line '" + line.substr(0, 80) + "' (expected 'Key = Value')");
    }
    const std::string k = lower(key);
    auto numbers = [&](std::vector<double>& out) {
      out.clear();
      for (const std::string& w : split_ws(value)) {
        double x;
        if (!parse_double(w, x) || !std::isfinite(x))
          fail(path, "malformed MetaImage field " + key + " = '" + value.substr(0, 60) + "'");
        out.push_back(x);
      }
    };
    if (k == "objecttype") {
      if (lower(value) != "image")
        fail(path, "MetaImage ObjectType is '" + value.substr(0, 40) + "', not Image");
    } else if (k == "ndims") {
      if (!parse_size(value, ndims))
        fail(path, "malformed MetaImage field NDims = '" + value.substr(0, 40) + "'");
      have_ndims = true;
    } else if (k == "dimsize") {
      std::vector<std::size_t> d;
      for (const std::string& w : split_ws(value)) {
        std::size_t x;
        if (!parse_size(w, x))
          fail(path, "malformed MetaImage field DimSize = '" + value.substr(0, 60) + "'");
        d.push_back(x);
      }
      if (d.size() != 3)
        fail(path, "bad dimension count: MetaImage DimSize lists " + std::to_string(d.size()) +
                       " sizes, a 3D image needs 3");
      for (int a = 0; a < 3; ++a) vol.dims[std::size_t(a)] = d[std::size_t(a)];
      have_dims = true;
    } else if (k == "elementtype") {
      if (!metaimage_type(value, vol.type))
        fail(path, "unsupported MetaImage ElementType '" + value.substr(0, 40) +
                       "' (supported: MET_UCHAR, MET_CHAR, MET_USHORT, MET_SHORT, MET_UINT, MET_INT, "
                       "MET_LONG_LONG, MET_ULONG_LONG, MET_FLOAT, MET_DOUBLE)");
      have_type = true;
    } else if (k == "elementnumberofchannels") {
      if (!parse_size(value, channels)) fail(path, "malformed MetaImage ElementNumberOfChannels");
    } else if (k == "elementspacing") {
      numbers(spacing);
      have_spacing = true;
    } else if (k == "elementsize") {
      numbers(element_size);
    } else if (k == "offset" || k == "position" || k == "origin") {
      numbers(offset);
    } else if (k == "transformmatrix" || k == "rotation" || k == "orientation") {
      std::vector<double> m;
      numbers(m);
      if (m.size() == 9) {
        bool identity = true;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c)
            if (m[std::size_t(3 * r + c)] != (r == c ? 1.0 : 0.0)) identity = false;
        if (!identity)
          add_warning(vol.warning,
                      "MetaImage TransformMatrix is not the identity: rotation/flips ignored, "
                      "voxel index order kept");
      }
    } else if (k == "binarydata") {
      binary = metaimage_bool(path, key, value);
    } else if (k == "binarydatabyteordermsb" || k == "elementbyteordermsb") {
      msb = metaimage_bool(path, key, value);
    } else if (k == "compresseddata") {
      compressed = metaimage_bool(path, key, value);
    } else if (k == "headersize") {
      if (value == "-1")
        header_size = -1;
      else {
        std::size_t h;
        if (!parse_size(value, h))
          fail(path, "malformed MetaImage HeaderSize = '" + value.substr(0, 40) + "'");
        header_size = (long long)std::min<std::size_t>(h, std::size_t(1) << 40);
      }
    } else if (k == "elementdatafile") {
      data_file = value;
      break;  // the data (LOCAL) starts on the next line
    }
    // Other fields (Comment, AnatomicalOrientation, CenterOfRotation, ...) are not needed.
  }
  if (data_file.empty())
    fail(path, "MetaImage header has no ElementDataFile field (it must be the last field)");
  if (!have_ndims) fail(path, "MetaImage header has no NDims field");
  if (ndims != 3)
    fail(path, "bad dimension count: MetaImage NDims is " + std::to_string(ndims) + ", 3 required");
  if (!have_dims) fail(path, "MetaImage header has no DimSize field");
  if (!have_type) fail(path, "MetaImage header has no ElementType field");
  if (channels != 1)
    fail(path,
         "MetaImage ElementNumberOfChannels is " + std::to_string(channels) + " (vector images unsupported)");
  const std::size_t nbytes = checked_bytes(path, vol.dims, vol.type);
  const std::vector<double>& sp = have_spacing ? spacing : element_size;
  if (!sp.empty()) {
    if (sp.size() != 3) fail(path, "MetaImage ElementSpacing must list 3 values");
    for (int a = 0; a < 3; ++a) {
      const double x = sp[std::size_t(a)];
      if (!(x != 0.0)) fail(path, "MetaImage voxel spacing is zero");
      vol.spacing[std::size_t(a)] = std::abs(x);
      if (x < 0) add_warning(vol.warning, "negative MetaImage ElementSpacing: absolute value used");
    }
  }
  if (!offset.empty()) {
    if (offset.size() != 3) fail(path, "MetaImage Offset must list 3 values");
    for (int a = 0; a < 3; ++a) vol.origin[std::size_t(a)] = offset[std::size_t(a)];
  }

  std::vector<unsigned char> detached;
  const unsigned char* p = file.data() + pos;
  std::size_t avail = file.size() - pos;
  std::string data_name = path;
  if (lower(data_file) != "local") {
    if (data_file.find('%') != std::string::npos || lower(data_file).compare(0, 4, "list") == 0 ||
        split_ws(data_file).size() > 1)
      fail(path, "MetaImage multi-file data (ElementDataFile LIST or a file pattern) is not supported");
    data_name = (data_file[0] == '/') ? data_file : directory_of(path) + data_file;
    detached = read_file(data_name);
    p = detached.data();
    avail = detached.size();
    if (header_size == -1 && compressed)
      fail(path, "MetaImage HeaderSize = -1 is not allowed with CompressedData");
    skip_to_data(data_name, header_size, nbytes, p, avail);
  }
  if (!binary) {
    if (compressed) fail(path, "MetaImage CompressedData with BinaryData = False is not supported");
    vol.bytes = parse_ascii(data_name, p, avail, nbytes / voxel_bytes(vol.type), vol.type);
    return vol;
  }
  if (compressed) {
    vol.bytes = inflate_data(p, avail, nbytes, data_name, true);
  } else {
    vol.bytes = raw_bytes(data_name, p, avail, nbytes);
  }
  if (msb == host_is_little_endian()) swap_bytes(vol.bytes, voxel_bytes(vol.type));
  return vol;
}

}  // namespace image_io
}  // namespace internal
}  // namespace Lattice_cleaving_3
}  // namespace CGAL

#endif  // CGAL_LATTICE_CLEAVING_3_IO_IMAGE_READ_METAIMAGE_H
