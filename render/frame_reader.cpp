#include "render/frame_reader.h"

#include "render/input_error.h"
#include "sim/io/frame_layout.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace perigran::render {

namespace {

// Returns the value of attribute `name` inside one XML start tag, if present.
std::optional<std::string> tag_attribute(const std::string& tag, const std::string& name) {
  std::size_t pos = 0;
  while ((pos = tag.find(name, pos)) != std::string::npos) {
    const bool starts_word = pos > 0 && std::isspace(static_cast<unsigned char>(tag[pos - 1]));
    std::size_t p = pos + name.size();
    while (p < tag.size() && std::isspace(static_cast<unsigned char>(tag[p])))
      ++p;
    if (starts_word && p < tag.size() && tag[p] == '=') {
      ++p;
      while (p < tag.size() && std::isspace(static_cast<unsigned char>(tag[p])))
        ++p;
      if (p < tag.size() && (tag[p] == '"' || tag[p] == '\'')) {
        const char quote = tag[p];
        const std::size_t end = tag.find(quote, p + 1);
        if (end == std::string::npos) return std::nullopt;
        return tag.substr(p + 1, end - p - 1);
      }
    }
    pos += name.size();
  }
  return std::nullopt;
}

// Collects VTK error events of one reader instead of letting them go to the global output
// window, so a corrupt file becomes one clear message.
class ErrorCollector {
public:
  explicit ErrorCollector(vtkObject* observed) {
    callback_->SetClientData(this);
    callback_->SetCallback([](vtkObject*, unsigned long, void* client, void* call_data) {
      auto* self = static_cast<ErrorCollector*>(client);
      if (self->message_.empty() && call_data) self->message_ = static_cast<const char*>(call_data);
      if (self->message_.empty()) self->message_ = "unknown VTK error";
    });
    observed->AddObserver(vtkCommand::ErrorEvent, callback_);
    observed->AddObserver(vtkCommand::WarningEvent, callback_);
  }
  const std::string& message() const { return message_; }

private:
  vtkNew<vtkCallbackCommand> callback_;
  std::string message_;
};

// VTK 9.1's XML reader is not safe on malformed headers: a <DataArray> whose type it does not
// know makes vtkXMLReader::ReadXMLInformation dereference a null array (a crash, found by
// tests/fuzz). So the start tags of the XML part (everything before <AppendedData>, whose raw
// bytes may hold anything) are checked here first: every DataArray must have one of the numeric
// types perigran writes or VTK reads safely, a known format, and sane counts.
// The block header of an appended array: its byte count (raw), or for compressed data the number
// of blocks, the block size and the compressed sizes. VTK 9.1 allocates what a header claims before
// it reads anything, so a corrupted header (2⁵¹ bytes, found by tests/fuzz) must be caught here.
void check_appended_header(const fs::path& vtp, const std::string& file, std::size_t data_start,
                           std::size_t offset, std::size_t header_size, bool compressed,
                           bool base64) {
  auto fail = [&](const std::string& what) {
    throw InputError(vtp.string() + ": appended data at offset " + std::to_string(offset) + " " +
                     what);
  };
  const std::size_t words = compressed ? 3 : 1;
  std::string header;
  const std::size_t at = data_start + offset;
  if (base64) {
    // Base64 of the header's first `words` integers (VTK encodes the header on its own).
    const std::size_t chars = 4 * ((words * header_size + 2) / 3);
    if (at > file.size() || file.size() - at < chars) fail("runs past the end of the file");
    static const std::string alphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    unsigned bits = 0;
    int count = 0;
    for (std::size_t i = 0; i < chars; ++i) {
      const char c = file[at + i];
      if (c == '=') break;
      const auto v = alphabet.find(c);
      if (v == std::string::npos) fail("is not base64");
      bits = (bits << 6) | static_cast<unsigned>(v);
      count += 6;
      if (count >= 8) {
        count -= 8;
        header.push_back(static_cast<char>((bits >> count) & 0xff));
      }
    }
  } else {
    if (at > file.size() || file.size() - at < words * header_size)
      fail("runs past the end of the file");
    header = file.substr(at, words * header_size);
  }
  if (header.size() < words * header_size) fail("has a short header");
  auto word = [&](std::size_t k) {
    std::uint64_t v = 0;
    for (std::size_t b = 0; b < header_size; ++b)
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(header[k * header_size + b]))
           << (8 * b);
    return v;
  };
  const std::uint64_t limit = base64 || compressed ? (std::uint64_t{1} << 30) : file.size();
  if (!compressed) {
    if (word(0) > limit)
      fail("claims " + std::to_string(word(0)) + " bytes, more than the file holds");
  } else {
    const std::uint64_t blocks = word(0), block_size = word(1);
    if (blocks > file.size() || (blocks > 0 && block_size > limit / blocks))
      fail("claims " + std::to_string(blocks) + " blocks of " + std::to_string(block_size) +
           " bytes");
  }
}

void check_data_array_tags(const fs::path& vtp) {
  std::ifstream in(vtp, std::ios::binary);
  if (!in) throw InputError("cannot open frame file " + vtp.string());
  const std::string file((std::istreambuf_iterator<char>(in)), {});
  std::string xml = file;
  const std::size_t appended_tag = file.find("<AppendedData");
  if (appended_tag != std::string::npos) xml.resize(appended_tag);
  // VTK makes an array of every element nested in a data section, whatever its name, and a name it
  // does not expect crashed it as an unknown type does (<DataArrcy> in <FieldData>: a campaign
  // find, tests/fuzz/corpus/frame/broken_unknown_element_in_field_data.vtp). Only the elements
  // PolyData files are made of may appear.
  static const char* const kElements[] = {"VTKFile",   "PolyData", "FieldData", "Piece",
                                          "PointData", "CellData", "Points",    "Verts",
                                          "Lines",     "Strips",   "Polys",     "DataArray"};
  for (std::size_t at = xml.find('<'); at != std::string::npos; at = xml.find('<', at + 1)) {
    const char first = at + 1 < xml.size() ? xml[at + 1] : '>';
    if (first == '/' || first == '?' || first == '!') continue; // closing tags, <?xml, comments
    std::size_t end = at + 1;
    while (end < xml.size() && !std::isspace(static_cast<unsigned char>(xml[end])) &&
           xml[end] != '>' && xml[end] != '/')
      ++end;
    const std::string name = xml.substr(at + 1, end - at - 1);
    if (std::find_if(std::begin(kElements), std::end(kElements),
                     [&](const char* e) { return name == e; }) == std::end(kElements))
      throw InputError(vtp.string() + ": unexpected element <" + name.substr(0, 40) +
                       "> (a PolyData frame holds VTKFile, PolyData, FieldData, Piece, PointData, "
                       "CellData, Points, Verts, Lines, Strips, Polys and DataArray elements)");
  }
  // Where the appended bytes begin (after the '_' that follows <AppendedData ...>), and how they
  // are laid out, from the <VTKFile> and <AppendedData> tags.
  std::size_t data_start = std::string::npos;
  bool base64 = false;
  if (appended_tag != std::string::npos) {
    const std::size_t close = file.find('>', appended_tag);
    const std::size_t underscore = close == std::string::npos ? close : file.find('_', close);
    if (underscore == std::string::npos)
      throw InputError(vtp.string() + ": <AppendedData> without its '_' marker");
    // VTK takes the first character after the tag that is not white space as the '_' marker and,
    // when it is something else, scans on to a position of its own: the headers it then reads are
    // not the ones checked below (a fuzz find,
    // tests/fuzz/corpus/frame/broken_huge_allocation_no_marker.vtp).
    std::size_t marker = close + 1;
    while (marker < file.size() && std::isspace(static_cast<unsigned char>(file[marker])))
      ++marker;
    if (marker != underscore)
      throw InputError(
          vtp.string() + ": <AppendedData> is not followed by its '_' marker (found byte " +
          std::to_string(marker < file.size() ? static_cast<unsigned char>(file[marker]) : 0) +
          " instead)");
    data_start = underscore + 1;
    base64 = tag_attribute(file.substr(appended_tag, close - appended_tag), "encoding")
                 .value_or("base64") != "raw";
  }
  const std::size_t root_end = xml.find('>', xml.find("<VTKFile"));
  const std::string root = root_end == std::string::npos ? std::string() : xml.substr(0, root_end);
  const std::size_t header_size =
      tag_attribute(root, "header_type").value_or("UInt32") == "UInt64" ? 8 : 4;
  const bool compressed = tag_attribute(root, "compressor").has_value();
  if (tag_attribute(root, "byte_order").value_or("LittleEndian") != "LittleEndian" &&
      data_start != std::string::npos)
    throw InputError(vtp.string() + ": big-endian appended data is not supported");
  static const char* const kTypes[] = {"Int8",   "UInt8", "Int16",  "UInt16",  "Int32",
                                       "UInt32", "Int64", "UInt64", "Float32", "Float64"};
  static const char* const kFormats[] = {"ascii", "binary", "appended"};
  auto count_ok = [](const std::optional<std::string>& value, long long lo, long long hi) {
    if (!value) return true;
    try {
      std::size_t used = 0;
      const long long v = std::stoll(*value, &used);
      return used == value->size() && v >= lo && v <= hi;
    } catch (const std::exception&) {
      return false;
    }
  };
  // The sizes VTK allocates for an array come from the XML (NumberOfPoints, NumberOfTuples, the
  // cell counts), not from the appended bytes. Each array's size is therefore worked out here from
  // the same attributes and must be what its appended block holds, so no claim can exceed the file.
  const std::size_t piece_at = xml.find("<Piece");
  const std::string piece = piece_at == std::string::npos
                                ? std::string()
                                : xml.substr(piece_at, xml.find('>', piece_at) - piece_at);
  auto piece_count = [&](const char* name) -> std::uint64_t {
    const auto value = tag_attribute(piece, name);
    if (!count_ok(value, 0, static_cast<long long>(file.size())))
      throw InputError(vtp.string() + ": <Piece> " + name + "=\"" + value.value_or("") +
                       "\" (expected a count no larger than the file's " +
                       std::to_string(file.size()) + " bytes)");
    return value ? static_cast<std::uint64_t>(std::stoll(*value)) : 0;
  };
  const std::uint64_t points = piece_count("NumberOfPoints");
  const std::uint64_t cells = piece_count("NumberOfVerts") + piece_count("NumberOfLines") +
                              piece_count("NumberOfStrips") + piece_count("NumberOfPolys");
  // The innermost enclosing section of a DataArray, by the last section tag opened before it.
  auto section_of = [&](std::size_t at) -> std::string {
    static const char* const kSections[] = {"FieldData", "PointData", "CellData", "Points",
                                            "Verts",     "Lines",     "Strips",   "Polys"};
    std::string best;
    std::size_t best_at = 0;
    for (const char* section : kSections) {
      const std::string open = std::string("<") + section;
      std::size_t found = xml.rfind(open, at);
      while (found != std::string::npos) {
        const char next = found + open.size() < xml.size() ? xml[found + open.size()] : '>';
        if (next == '>' || std::isspace(static_cast<unsigned char>(next))) break;
        found = found == 0 ? std::string::npos : xml.rfind(open, found - 1);
      }
      if (found != std::string::npos && found + 1 > best_at) {
        const std::size_t closed = xml.rfind(std::string("</") + section, at);
        if (closed == std::string::npos || closed < found) best = section, best_at = found + 1;
      }
    }
    return best;
  };
  auto cell_count = [&](const std::string& section) -> std::uint64_t {
    return piece_count(("NumberOf" + section).c_str());
  };
  // The connectivity of the current cell section, whose length its offsets' last entry gives.
  std::string connectivity_section;
  std::uint64_t connectivity_values = 0;
  std::size_t pos = 0;
  while ((pos = xml.find("<DataArray", pos)) != std::string::npos) {
    const std::size_t end = xml.find('>', pos);
    if (end == std::string::npos)
      throw InputError(vtp.string() + ": unterminated <DataArray> element");
    const std::string tag = xml.substr(pos, end - pos);
    const auto type = tag_attribute(tag, "type");
    if (!type || std::find(std::begin(kTypes), std::end(kTypes), *type) == std::end(kTypes))
      throw InputError(vtp.string() + ": <DataArray> of type \"" + type.value_or("") +
                       "\" (expected a numeric type such as Float64 or Int64)");
    const auto format = tag_attribute(tag, "format");
    if (format &&
        std::find(std::begin(kFormats), std::end(kFormats), *format) == std::end(kFormats))
      throw InputError(vtp.string() + ": <DataArray> with format \"" + *format + "\"");
    if (!count_ok(tag_attribute(tag, "NumberOfComponents"), 1, 64) ||
        !count_ok(tag_attribute(tag, "NumberOfTuples"), 0, 1LL << 40))
      throw InputError(vtp.string() +
                       ": <DataArray> with an impossible NumberOfComponents or NumberOfTuples");
    // Only the layout perigran run writes is read: appended raw binary, uncompressed. Other
    // layouts would reach VTK code that trusts sizes and cell offsets read from the file.
    if (!format || *format != "appended" || base64 || compressed)
      throw InputError(
          vtp.string() + ": <DataArray> \"" + tag_attribute(tag, "Name").value_or("") +
          "\" is not appended raw binary without compression (the layout perigran run writes)");
    const auto offset = tag_attribute(tag, "offset");
    if (data_start == std::string::npos || !offset ||
        !count_ok(offset, 0, static_cast<long long>(file.size())))
      throw InputError(vtp.string() +
                       ": appended <DataArray> without valid offset or <AppendedData>");
    const auto at = static_cast<std::size_t>(std::stoll(*offset));
    check_appended_header(vtp, file, data_start, at, header_size, compressed, base64);
    const auto name = tag_attribute(tag, "Name");
    if (!name || name->empty())
      throw InputError(vtp.string() + ": a <DataArray> of type " + *type +
                       " has no Name attribute");
    const std::uint64_t width = std::stoi(type->substr(type->find_first_of("0123456789"))) / 8;
    const auto components_attribute = tag_attribute(tag, "NumberOfComponents");
    const std::uint64_t components = components_attribute ? std::stoll(*components_attribute) : 1;
    const std::string section = section_of(pos);
    std::uint64_t tuples = 0;
    if (section == "FieldData") {
      const auto value = tag_attribute(tag, "NumberOfTuples");
      if (!value)
        throw InputError(vtp.string() + ": field array \"" + *name + "\" has no NumberOfTuples");
      tuples = std::stoll(*value);
    } else if (section == "PointData" || section == "Points") {
      tuples = points;
    } else if (section == "CellData") {
      tuples = cells;
    } else if (!section.empty() && *name == "offsets") {
      tuples = cell_count(section);
    } else if (!section.empty() && *name == "connectivity") {
      tuples = 0; // checked against its section's offsets, below
    } else {
      throw InputError(vtp.string() + ": <DataArray> \"" + *name +
                       "\" outside the sections of a PolyData piece");
    }
    std::uint64_t bytes = 0;
    for (std::size_t b = 0; b < header_size; ++b)
      bytes |= static_cast<std::uint64_t>(static_cast<unsigned char>(file[data_start + at + b]))
               << (8 * b);
    if (*name != "connectivity" && (tuples > file.size() || tuples * components * width != bytes))
      throw InputError(vtp.string() + ": array \"" + *name + "\" in <" + section +
                       "> should hold " + std::to_string(tuples) + " x " +
                       std::to_string(components) + " values of " + std::to_string(width) +
                       " bytes, but its appended block holds " + std::to_string(bytes) + " bytes");
    // Cell offsets must be non-decreasing and within their connectivity: VTK 9.1 allocates what the
    // last offset claims (2.6e14 entries in an input found by tests/fuzz).
    if (*name == "offsets" && (*type == "Int64" || *type == "Int32")) {
      std::int64_t previous = 0;
      for (std::uint64_t k = 0; k < bytes / width; ++k) {
        std::int64_t v = 0;
        std::memcpy(&v, &file[data_start + at + header_size + k * width], width);
        if (width == 4) v = static_cast<std::int32_t>(v);
        if (v < previous || v > static_cast<std::int64_t>(file.size()))
          throw InputError(vtp.string() +
                           ": cell offsets are not non-decreasing within the file's size");
        previous = v;
      }
      if (connectivity_section == section &&
          static_cast<std::uint64_t>(previous) != connectivity_values)
        throw InputError(vtp.string() + ": the <" + section + "> offsets end at " +
                         std::to_string(previous) + " but the connectivity holds " +
                         std::to_string(connectivity_values) + " values");
    }
    if (*name == "connectivity") {
      connectivity_section = section;
      connectivity_values = bytes / width;
    }
    pos = end;
  }
}

double field_scalar(vtkFieldData* fields, const char* name, bool* found = nullptr) {
  vtkDataArray* array =
      fields ? vtkDataArray::SafeDownCast(fields->GetAbstractArray(name)) : nullptr;
  if (found) *found = array && array->GetNumberOfTuples() > 0;
  return (array && array->GetNumberOfTuples() > 0) ? array->GetTuple1(0) : 0.0;
}

bool same_time(double a, double b) {
  return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a));
}

} // namespace

std::vector<CollectionEntry> read_collection(const fs::path& pvd) {
  std::ifstream in(pvd);
  if (!in) throw InputError("cannot open collection " + pvd.string());
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (text.find("<VTKFile") == std::string::npos || text.find("Collection") == std::string::npos)
    throw InputError(pvd.string() + " is not a ParaView collection (.pvd) file");
  std::vector<CollectionEntry> entries;
  std::size_t pos = 0;
  while ((pos = text.find("<DataSet", pos)) != std::string::npos) {
    const std::size_t end = text.find('>', pos);
    if (end == std::string::npos)
      throw InputError(pvd.string() + ": unterminated <DataSet> element");
    const std::string tag = text.substr(pos, end - pos);
    const auto time = tag_attribute(tag, "timestep");
    const auto file = tag_attribute(tag, "file");
    if (!time || !file)
      throw InputError(pvd.string() + ": <DataSet> without timestep or file attribute");
    CollectionEntry entry;
    try {
      std::size_t used = 0;
      entry.time = std::stod(*time, &used);
      if (used != time->size()) throw std::invalid_argument(*time);
    } catch (const std::exception&) {
      throw InputError(pvd.string() + ": timestep \"" + *time + "\" is not a number");
    }
    entry.file = fs::path(*file).is_absolute() ? fs::path(*file) : pvd.parent_path() / *file;
    entries.push_back(entry);
    pos = end;
  }
  std::stable_sort(
      entries.begin(), entries.end(),
      [](const CollectionEntry& a, const CollectionEntry& b) { return a.time < b.time; });
  return entries;
}

std::vector<FrameFiles> list_run_frames(const fs::path& run_dir) {
  if (!fs::is_directory(run_dir))
    throw InputError("run folder " + run_dir.string() + " does not exist");
  const fs::path particles_pvd = run_dir / frame_layout::collection_name(frame_layout::kParticles);
  if (!fs::exists(particles_pvd))
    throw InputError(run_dir.string() +
                     " holds no particles.pvd (is it the --out folder of perigran run?)");
  const std::vector<CollectionEntry> particles = read_collection(particles_pvd);
  std::vector<CollectionEntry> walls;
  if (fs::exists(run_dir / frame_layout::collection_name(frame_layout::kWall)))
    walls = read_collection(run_dir / frame_layout::collection_name(frame_layout::kWall));
  std::vector<FrameFiles> frames;
  std::size_t w = 0;
  for (const CollectionEntry& p : particles) {
    FrameFiles f{p.time, p.file, std::nullopt};
    if (!walls.empty()) {
      while (w < walls.size() && walls[w].time < p.time && !same_time(walls[w].time, p.time))
        ++w;
      if (w >= walls.size() || !same_time(walls[w].time, p.time)) {
        std::ostringstream message;
        message << run_dir.string() << "/wall.pvd has no frame at t = " << p.time
                << ", which particles.pvd lists";
        throw InputError(message.str());
      }
      f.wall = walls[w].file;
    }
    frames.push_back(f);
  }
  return frames;
}

SphereSet read_sphere_file(const fs::path& vtp, ParticleFrame* labels_out, bool* surface_out) {
  if (!fs::is_regular_file(vtp)) throw InputError("missing frame file " + vtp.string());
  check_data_array_tags(vtp);
  vtkNew<vtkXMLPolyDataReader> reader;
  ErrorCollector errors(reader);
  reader->SetFileName(vtp.c_str());
  reader->Update();
  vtkPolyData* data = reader->GetOutput();
  if (!errors.message().empty() || !data)
    throw InputError("cannot read frame file " + vtp.string() +
                     " (truncated or corrupt): " + errors.message());
  SphereSet set;
  const vtkIdType n = data->GetNumberOfPoints();
  vtkPointData* point_data = data->GetPointData();
  vtkDataArray* radius = point_data->GetArray(frame_layout::kRadius);
  vtkDataArray* id = point_data->GetArray(frame_layout::kId);
  vtkDataArray* velocity = point_data->GetArray(frame_layout::kVelocity);
  if (!radius && surface_out && data->GetNumberOfPolys() > 0) { // a surface: no spheres to read
    *surface_out = true;
    return {};
  }
  if (n > 0 && (!radius || radius->GetNumberOfTuples() != n))
    throw InputError(vtp.string() + " lacks the point array \"radius\"");
  if (velocity && (velocity->GetNumberOfComponents() != 3 || velocity->GetNumberOfTuples() != n))
    throw InputError(vtp.string() + ": point array \"velocity\" is not one 3-vector per point");
  if (id && id->GetNumberOfTuples() != n)
    throw InputError(vtp.string() + ": point array \"id\" has the wrong length");
  set.centres.resize(n);
  set.radii.resize(n);
  set.ids.resize(n);
  if (velocity) set.velocities.resize(n);
  for (vtkIdType i = 0; i < n; ++i) {
    double p[3];
    data->GetPoint(i, p);
    set.centres[i] = {p[0], p[1], p[2]};
    set.radii[i] = radius->GetTuple1(i);
    set.ids[i] = id ? static_cast<std::int64_t>(id->GetTuple1(i)) : std::int64_t(i);
    if (velocity) {
      const double* v = velocity->GetTuple3(i);
      set.velocities[i] = {v[0], v[1], v[2]};
    }
    if (!std::isfinite(p[0] + p[1] + p[2] + set.radii[i]) || set.radii[i] < 0)
      throw InputError(vtp.string() + ": point " + std::to_string(i) +
                       " has a non-finite position or radius");
  }
  if (labels_out) {
    vtkFieldData* fields = data->GetFieldData();
    labels_out->time = field_scalar(fields, frame_layout::kTime);
    labels_out->step = static_cast<std::int64_t>(field_scalar(fields, frame_layout::kStep));
    labels_out->j_over_jtilde =
        field_scalar(fields, frame_layout::kJOverJTilde, &labels_out->has_j_over_jtilde);
  }
  return set;
}

ParticleFrame read_frame(const FrameFiles& files) {
  ParticleFrame frame;
  frame.transported = read_sphere_file(files.particles, &frame);
  if (files.wall) frame.wall = read_sphere_file(*files.wall, nullptr, &frame.wall_is_surface);
  return frame;
}

} // namespace perigran::render
