// A thin encoder of sphere frames in VTK's XML PolyData format (.vtp): the bytes that
// vtkXMLPolyDataWriter writes for them as perigran drives it (appended raw binary, UInt64 block
// headers, no compressor), without VTK's pipeline, which costs most of a 200-sphere frame's time
// (docs/speed-history.md). tests/sim/vtp_spheres_test.cpp writes frames both ways and compares
// them byte for byte, and reads them back with vtkXMLPolyDataReader.
//
// The file, in the order VTK writes it:
//   FieldData  TIME, J_over_Jtilde (Float64), step (Int64), one tuple each
//   Piece      N points, N vertex cells, no lines, strips or polygons
//   PointData  id (Int32), radius (Scalar; the active scalars), velocity (Scalar, 3 components)
//   Points     positions (Scalar, 3 components)
//   Verts      connectivity 0 … N−1, offsets 1 … N (each cell's end), Int32; the other cell kinds
//              empty
// (Int32 ids and cells: VTK's writer with SetIdTypeToInt32; they halve what Int64 would take of a
// wall frame's bytes, and no frame holds 2^31 spheres.)
//   AppendedData  each array as a UInt64 byte count and its bytes, at the offsets in the header
// Each data array's header carries RangeMin/RangeMax, printed like %.11g: the values' range, or
// for 3 components the range of the tuples' Euclidean norms (computed in double); the cells'
// arrays carry empty ranges. Attribute values are padded with spaces to 20 characters, the
// room VTK leaves to write them after the data.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace perigran {

template <class Scalar> // double (mobile spheres) or float (the wall)
struct VtpSpheres {
  std::int64_t step = 0;
  double time = 0, J_over_Jtilde = 0;
  std::int64_t n = 0;
  const Scalar* position = nullptr; // 3 n values, x y z per sphere
  const Scalar* velocity = nullptr; // 3 n
  const Scalar* radius = nullptr;   // n
  const std::int32_t* counting = nullptr; // 0, 1, …, n: ids and connectivity 0 … n−1, offsets 1 … n
  // VTK's writer, handed the same id and radius arrays a second time, finds the range it cached in
  // their information on the first write and writes an (empty) element for them: "> … </DataArray>"
  // instead of "/>". True for every frame of a series after the first with those arrays.
  bool arrays_written_before = false;
};

// A file as the pieces to write in order: the XML header, then each array's UInt64 byte count and
// its bytes, then the closing tags. The arrays' bytes are not copied: their pieces point into the
// frame's arrays (and the counts into this object), so write them before either changes.
struct VtpPieces {
  struct Piece {
    const void* data;
    std::size_t size;
  };
  std::string header;
  std::uint64_t counts[16] = {};
  std::vector<Piece> pieces;
  std::size_t bytes() const;
};

// Fills out and returns true; or returns false when a value is not finite, or there are no
// spheres or 2^31 or more, where VTK's own rules for ranges apply (the caller then writes the frame
// with VTK's writer).
template <class Scalar> bool encode_vtp_spheres(const VtpSpheres<Scalar>& frame, VtpPieces& out);

} // namespace perigran
