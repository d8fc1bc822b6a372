#include "sim/io/vtp_spheres.h"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

namespace perigran {

namespace {

// ` name="value"` with the value padded to 20 characters.
void attribute(std::string& out, const char* name, const char* value) {
  out += ' ';
  out += name;
  out += "=\"";
  out += value;
  out += '"';
  const std::size_t length = std::strlen(value);
  if (length < 20) out.append(20 - length, ' ');
}

void attribute(std::string& out, const char* name, std::uint64_t value) {
  char text[32];
  *std::to_chars(text, text + sizeof text - 1, value).ptr = '\0';
  attribute(out, name, text);
}

struct Range {
  bool empty = true; // the cells' arrays: RangeMin="" RangeMax=""
  double min = 0, max = 0;
};

// One data array of the header and its block in the appended data.
struct Block {
  const char* type;
  const char* name;
  int components;      // 0: no NumberOfComponents attribute (one component)
  std::int64_t tuples; // > 0 only for the field data (NumberOfTuples)
  Range range;
  const void* data;
  std::uint64_t bytes;
  bool open_element; // "> … </DataArray>" instead of "/>"
};

void header_line(std::string& out, const char* indent, const Block& b, std::uint64_t offset) {
  out += indent;
  out += "<DataArray type=\"";
  out += b.type;
  out += "\" Name=\"";
  out += b.name;
  out += '"';
  if (b.tuples > 0) out += " NumberOfTuples=\"" + std::to_string(b.tuples) + '"';
  if (b.components > 0) out += " NumberOfComponents=\"" + std::to_string(b.components) + '"';
  out += " format=\"appended\"";
  // As printf's "%.11g" (VTK's writer prints 11 digits), by std::to_chars, which the standard
  // defines as that conversion: glibc's printf takes each double through multiple-precision
  // arithmetic.
  char lo[32] = "", hi[32] = "";
  if (!b.range.empty) {
    *std::to_chars(lo, lo + sizeof lo - 1, b.range.min, std::chars_format::general, 11).ptr = '\0';
    *std::to_chars(hi, hi + sizeof hi - 1, b.range.max, std::chars_format::general, 11).ptr = '\0';
  }
  attribute(out, "RangeMin", lo);
  attribute(out, "RangeMax", hi);
  attribute(out, "offset", offset);
  if (b.open_element) {
    out += ">\n";
    out += indent;
    out += "</DataArray>\n";
  } else {
    out += "/>\n";
  }
}

template <class Scalar> const char* type_name() {
  return std::is_same_v<Scalar, double> ? "Float64" : "Float32";
}

// min and max of the values, or (3 components) of the norms sqrt(x² + y² + z²), in double; false
// if a value is not finite. The extremes do not depend on the order they are taken in, so the
// loops run in lanes (one running minimum and maximum would wait for each other at every value);
// a value that is not finite makes the result false whatever it did to them.
template <class Scalar> bool range_of(const Scalar* v, std::int64_t n, int components, Range& r) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  int finite = 1;
  // value(i): the i-th value, or the i-th squared norm; the same loop for both.
  auto extremes = [&](auto value) {
#pragma omp simd reduction(min : lo) reduction(max : hi) reduction(& : finite)
    for (std::int64_t i = 0; i < n; ++i) {
      const double s = value(i);
      finite &= static_cast<int>(std::isfinite(s));
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
  };
  if (components == 3)
    extremes([v](std::int64_t i) {
      const double x = v[3 * i], y = v[3 * i + 1], z = v[3 * i + 2];
      return x * x + y * y + z * z;
    });
  else
    extremes([v](std::int64_t i) { return static_cast<double>(v[i]); });
  if (!finite) return false;
  r.empty = false;
  r.min = components == 3 ? std::sqrt(lo) : lo;
  r.max = components == 3 ? std::sqrt(hi) : hi;
  return true;
}

} // namespace

template <class Scalar> bool encode_vtp_spheres(const VtpSpheres<Scalar>& f, VtpPieces& pieces) {
  const std::int64_t n = f.n;
  if (n <= 0 || n >= std::numeric_limits<std::int32_t>::max() || !std::isfinite(f.time) ||
      !std::isfinite(f.J_over_Jtilde))
    return false;
  Range position, velocity, radius;
  if (!range_of(f.position, n, 3, position) || !range_of(f.velocity, n, 3, velocity) ||
      !range_of(f.radius, n, 1, radius))
    return false;
  const double step = static_cast<double>(f.step);
  const std::uint64_t ids = 4 * static_cast<std::uint64_t>(n);
  const std::uint64_t scalars = sizeof(Scalar) * static_cast<std::uint64_t>(n);
  const char* real = type_name<Scalar>();
  const bool again = f.arrays_written_before;
  const Block field[] = {
      {"Float64", "TIME", 0, 1, {false, f.time, f.time}, &f.time, 8, false},
      {"Float64",
       "J_over_Jtilde",
       0,
       1,
       {false, f.J_over_Jtilde, f.J_over_Jtilde},
       &f.J_over_Jtilde,
       8,
       false},
      {"Int64", "step", 0, 1, {false, step, step}, &f.step, 8, false},
  };
  const Block point[] = {
      {"Int32", "id", 0, 0, {false, 0.0, static_cast<double>(n - 1)}, f.counting, ids, again},
      {real, "radius", 0, 0, radius, f.radius, scalars, again},
      {real, "velocity", 3, 0, velocity, f.velocity, 3 * scalars, false},
  };
  const Block points = {real, "Points", 3, 0, position, f.position, 3 * scalars, false};
  const Block verts[] = {
      {"Int32", "connectivity", 0, 0, {}, f.counting, ids, false},
      {"Int32", "offsets", 0, 0, {}, f.counting + 1, ids, false},
  };
  const Block none[] = {
      {"Int32", "connectivity", 0, 0, {}, nullptr, 0, false},
      {"Int32", "offsets", 0, 0, {}, nullptr, 0, false},
  };

  std::string& out = pieces.header;
  out.clear();
  pieces.pieces.clear();
  std::uint64_t offset = 0;
  auto line = [&](const char* indent, const Block& b) {
    header_line(out, indent, b, offset);
    offset += 8 + b.bytes;
  };
  out += "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n  <PolyData>\n    <FieldData>\n";
  for (const Block& b : field)
    line("      ", b);
  out += "    </FieldData>\n    <Piece";
  attribute(out, "NumberOfPoints", static_cast<std::uint64_t>(n));
  attribute(out, "NumberOfVerts", static_cast<std::uint64_t>(n));
  attribute(out, "NumberOfLines", std::uint64_t{0});
  attribute(out, "NumberOfStrips", std::uint64_t{0});
  attribute(out, "NumberOfPolys", std::uint64_t{0});
  out += ">\n      <PointData Scalars=\"radius\">\n";
  for (const Block& b : point)
    line("        ", b);
  out += "      </PointData>\n      <CellData>\n      </CellData>\n      <Points>\n";
  line("        ", points);
  out += "      </Points>\n";
  const char* kinds[] = {"Verts", "Lines", "Strips", "Polys"};
  for (int k = 0; k < 4; ++k) {
    out += "      <";
    out += kinds[k];
    out += ">\n";
    for (const Block& b : k == 0 ? verts : none)
      line("        ", b);
    out += "      </";
    out += kinds[k];
    out += ">\n";
  }
  out += "    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _";
  // The blocks, little-endian as this machine's memory (the header says LittleEndian).
  static_assert(std::endian::native == std::endian::little);
  pieces.pieces.push_back({out.data(), out.size()});
  std::size_t next = 0;
  auto block = [&](const Block& b) {
    pieces.counts[next] = b.bytes;
    pieces.pieces.push_back({&pieces.counts[next++], 8});
    if (b.bytes) pieces.pieces.push_back({b.data, b.bytes});
  };
  for (const Block& b : field)
    block(b);
  for (const Block& b : point)
    block(b);
  block(points);
  for (const Block& b : verts)
    block(b);
  for (int k = 1; k < 4; ++k)
    for (const Block& b : none)
      block(b);
  static const char tail[] = "\n  </AppendedData>\n</VTKFile>\n";
  pieces.pieces.push_back({tail, sizeof tail - 1});
  return true;
}

std::size_t VtpPieces::bytes() const {
  std::size_t n = 0;
  for (const Piece& p : pieces)
    n += p.size;
  return n;
}

template bool encode_vtp_spheres<double>(const VtpSpheres<double>&, VtpPieces&);
template bool encode_vtp_spheres<float>(const VtpSpheres<float>&, VtpPieces&);

} // namespace perigran
