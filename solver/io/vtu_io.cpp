// VTK-backed mesh and field I/O.
#include "solver/io/vtu_io.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObject.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "solver/core/error.hpp"
#include "solver/io/atomic_file.hpp"

namespace tamale {

namespace {

// Limits of a mesh file this solver can use (a run of 5·10⁷ hexahedra is beyond an explicit solver on one machine).
constexpr long long kMaxVtuCount = 50'000'000;

std::string attribute(const std::string& tag, const std::string& name, bool& found) {
  // name="value" with name a whole word (so "offset" does not match "NumberOfComponentsoffset").
  std::size_t pos = 0;
  while ((pos = tag.find(name + "=\"", pos)) != std::string::npos) {
    if (pos > 0 && (std::isalnum(static_cast<unsigned char>(tag[pos - 1])) || tag[pos - 1] == '_')) {
      pos += name.size();
      continue;
    }
    const std::size_t b = pos + name.size() + 2, e = tag.find('"', b);
    if (e == std::string::npos) break;
    found = true;
    return tag.substr(b, e - b);
  }
  found = false;
  return "";
}

bool whole_number(const std::string& s, long long lo, long long hi, long long& v) {
  if (s.empty() || s.size() > 19) return false;
  for (char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  v = std::strtoll(s.c_str(), nullptr, 10);
  return v >= lo && v <= hi;
}

// VTK's XML reader trusts the header: NumberOfCells="-1", a huge NumberOfComponents or an offset past the data make
// it read out of bounds (exit 139). The XML part (everything before the raw appended data) is checked first.
void check_vtu_header(const std::filesystem::path& path, const std::string& bytes) {
  const std::string name = path.string() + ": not a usable .vtu mesh: ";
  const std::size_t appended = bytes.find("<AppendedData");
  const std::string xml = bytes.substr(0, appended);
  std::size_t data_size = 0;
  if (appended != std::string::npos) {
    const std::size_t underscore = bytes.find('_', appended);
    if (underscore == std::string::npos) throw InputError(name + "<AppendedData> without its '_' data marker");
    // Only white space between the tag and the marker: anything else (tamale_fuzz seed 7: a '<' there) moves where
    // VTK's parser starts the data away from where these checks read the block headers, and VTK then allocates what
    // a header read from the wrong place says (several GB).
    const std::size_t tag_end = bytes.find('>', appended);
    if (tag_end == std::string::npos || tag_end > underscore ||
        bytes.find_first_not_of(" \t\r\n", tag_end + 1) != underscore)
      throw InputError(name + "text between <AppendedData> and its '_' data marker");
    data_size = bytes.size() - underscore - 1;
  }
  if (xml.find("<VTKFile") == std::string::npos) throw InputError(name + "no <VTKFile> element");
  std::size_t pieces = 0;
  std::string section;                  // the array section open at this tag ("" outside one)
  std::set<std::string> names_in_section;
  bool open_array = false;              // the last tag opened an array element that is not closed yet
  std::size_t text_from = std::string::npos;  // just after the previous tag (npos before the first)
  std::size_t header_bytes = 4;  // header_type UInt32 (VTK's default) or UInt64
  bool compressed = false;
  long long points = 0, cells = 0;
  const std::size_t data_start = appended == std::string::npos ? 0 : bytes.size() - data_size;
  // The block header of an appended array (at its offset): uncompressed, one size; compressed, the block count, the
  // block size, the last block's size and each block's compressed size. VTK allocates what these say before it
  // reads, so they are held to what the file's counts allow and to the bytes the file has.
  // `expected`: the array's size in bytes from the counts, or -1 where the file does not fix it (strings).
  auto check_block = [&](const std::string& label, std::size_t offset, long long expected) {
    auto word = [&](std::size_t k, const char* what) -> unsigned long long {
      const std::size_t at = data_start + offset + k * header_bytes;
      if (at + header_bytes > bytes.size()) throw InputError(name + label + "the data header is cut short (" + what + ")");
      unsigned long long w = 0;
      if (header_bytes == 4) {
        std::uint32_t u = 0;
        std::memcpy(&u, &bytes[at], 4);
        w = u;
      } else {
        std::uint64_t u = 0;
        std::memcpy(&u, &bytes[at], 8);
        w = u;
      }
      return w;
    };
    const unsigned long long limit = 8ull * 64 * static_cast<unsigned long long>(points + cells) + (1ull << 20);
    const unsigned long long left = bytes.size() - (data_start + offset);
    if (!compressed) {
      const unsigned long long size = word(0, "size");
      if (size > limit || size > left || (expected >= 0 && size != static_cast<unsigned long long>(expected)))
        throw InputError(name + label + "the data block claims " + std::to_string(size) + " bytes" +
                         (expected >= 0 ? ", the counts give " + std::to_string(expected) : std::string()));
      return;
    }
    const unsigned long long blocks = word(0, "block count"), block = word(1, "block size"), last = word(2, "last block");
    if (blocks > (1ull << 20) || block > limit || last > block || blocks * block > limit)
      throw InputError(name + label + "the compressed data header claims " + std::to_string(blocks) + " blocks of " +
                       std::to_string(block) + " bytes");
    unsigned long long total = 0;
    for (unsigned long long b = 0; b < blocks; ++b) total += word(3 + b, "compressed sizes");
    if (total > left) throw InputError(name + label + "the compressed blocks run past the end of the file");
    // The uncompressed size the header gives (the last block may be partial) must be what the counts give: VTK read
    // past its buffers when a block count was damaged to 0.
    const unsigned long long size = blocks == 0 ? 0 : (blocks - 1) * block + (last == 0 ? block : last);
    if (expected >= 0 && size != static_cast<unsigned long long>(expected))
      throw InputError(name + label + "the compressed data holds " + std::to_string(size) + " bytes, the counts give " +
                       std::to_string(expected));
  };
  for (std::size_t pos = 0; (pos = xml.find('<', pos)) != std::string::npos; ++pos) {
    const std::size_t close = xml.find('>', pos);
    if (close == std::string::npos) throw InputError(name + "an XML tag is not closed");
    const std::string tag = xml.substr(pos, close - pos);
    bool found = false;
    long long v = 0;
    // Between elements only white space (array contents aside): VTK took stray text in <Cells> as a cue to read
    // strings past their end, allocating gigabytes (tamale_fuzz seed 1).
    if (!open_array && pos > text_from &&
        xml.find_first_not_of(" \t\r\n", text_from) < pos)
      throw InputError(name + "text outside an element before '" + tag.substr(0, 40) + "'");
    text_from = close + 1;
    // Structure: an array sits directly in one section (Points, Cells, PointData, CellData, FieldData), its name is
    // unique there (VTK indexes arrays by their position and crashed on a repeated name), and an array element that
    // is not self-closing is closed before the next tag (no nesting).
    const bool is_array = tag.rfind("<DataArray", 0) == 0 || tag.rfind("<Array", 0) == 0;
    if (open_array) {
      if (tag.rfind("</DataArray", 0) != 0 && tag.rfind("</Array", 0) != 0)
        throw InputError(name + "an array element holds another element");
      open_array = false;
      continue;
    }
    for (const char* sec : {"Points", "Cells", "PointData", "CellData", "FieldData"}) {
      if (tag.rfind(std::string("<") + sec, 0) == 0 && (tag.size() == std::strlen(sec) + 1 || tag[std::strlen(sec) + 1] == ' ')) {
        if (!section.empty()) throw InputError(name + "<" + sec + "> inside <" + section + ">");
        section = sec;
        names_in_section.clear();
        if (tag.back() == '/') section.clear();
      } else if (tag.rfind(std::string("</") + sec, 0) == 0) {
        if (section != sec) throw InputError(name + "</" + sec + "> closes no <" + sec + ">");
        section.clear();
      }
    }
    // Inside a section only array elements (tamale_fuzz seeds 9 and 10: '<Array type="String" Name=...' cut to
    // '<Ar Name=...' in <FieldData> made VTK's reader dereference a null pointer, exit 139).
    if (!section.empty() && !is_array && tag.size() > 1 && tag[1] != '/' && tag.rfind("<" + section, 0) != 0)
      throw InputError(name + "'" + tag.substr(0, 40) + "' in <" + section + ">: only <DataArray> or <Array> elements");
    if (is_array) {
      if (section.empty()) throw InputError(name + "an array outside <Points>, <Cells>, <PointData>, <CellData>, <FieldData>");
      const std::string array_name = attribute(tag, "Name", found);
      if (!names_in_section.insert(array_name).second)
        throw InputError(name + "two arrays named '" + array_name + "' in <" + section + ">");
      open_array = tag.back() != '/';
    }
    if (tag.rfind("<VTKFile", 0) == 0) {
      const std::string type = attribute(tag, "type", found);
      if (type != "UnstructuredGrid")
        throw InputError(name + "VTKFile type '" + type + "', expected UnstructuredGrid");
      const std::string header = attribute(tag, "header_type", found);
      if (found && header != "UInt32" && header != "UInt64")
        throw InputError(name + "header_type '" + header + "', expected UInt32 or UInt64");
      const std::string order = attribute(tag, "byte_order", found);
      if (found && order != "LittleEndian" && order != "BigEndian")
        throw InputError(name + "byte_order '" + order + "'");
      if (found && header == "UInt64") header_bytes = 8;
      const std::string comp = attribute(tag, "compressor", found);
      if (found && comp != "vtkZLibDataCompressor" && comp != "vtkLZ4DataCompressor" && comp != "vtkLZMADataCompressor")
        throw InputError(name + "compressor '" + comp + "'");
      compressed = found;
    } else if (tag.rfind("<Piece", 0) == 0) {
      ++pieces;
      for (const char* key : {"NumberOfPoints", "NumberOfCells"}) {
        const std::string text = attribute(tag, key, found);
        if (!found) throw InputError(name + "<Piece> without " + key);
        if (!whole_number(text, 0, kMaxVtuCount, v))
          throw InputError(name + key + "=\"" + text + "\" is not a count in [0, " + std::to_string(kMaxVtuCount) + "]");
        (std::string(key) == "NumberOfPoints" ? points : cells) = v;
      }
    } else if (tag.rfind("<DataArray", 0) == 0 || tag.rfind("<Array", 0) == 0) {  // Array: in <FieldData>
      const std::string array = attribute(tag, "Name", found);
      const std::string label = "DataArray '" + array + "': ";
      const std::string type = attribute(tag, "type", found);
      static const char* kTypes[] = {"Int8",   "UInt8",   "Int16",   "UInt16",  "Int32", "UInt32",
                                     "Int64",  "UInt64",  "Float32", "Float64", "String"};
      if (std::find(std::begin(kTypes), std::end(kTypes), type) == std::end(kTypes))
        throw InputError(name + label + "type '" + type + "'");
      const std::string comps = attribute(tag, "NumberOfComponents", found);
      if (found && !whole_number(comps, 1, 64, v))
        throw InputError(name + label + "NumberOfComponents=\"" + comps + "\" is not in [1, 64]");
      const std::string tuples = attribute(tag, "NumberOfTuples", found);
      if (found && !whole_number(tuples, 0, kMaxVtuCount, v))
        throw InputError(name + label + "NumberOfTuples=\"" + tuples + "\" is not a count");
      const std::string format = attribute(tag, "format", found);
      if (format != "ascii" && format != "binary" && format != "appended")
        throw InputError(name + label + "format '" + format + "'");
      if (format == "appended") {
        const std::string offset = attribute(tag, "offset", found);
        if (appended == std::string::npos) throw InputError(name + label + "appended, but the file has no <AppendedData>");
        if (!found || !whole_number(offset, 0, static_cast<long long>(data_size) - 1, v))
          throw InputError(name + label + "offset \"" + offset + "\" is outside the appended data (" +
                           std::to_string(data_size) + " bytes)");
        if (pieces > 1) throw InputError(name + label + "in a second <Piece>");
        long long expected = -1;  // bytes: values per tuple x tuples x bytes per value
        const long long width = type.size() >= 2 && (type.substr(type.size() - 2) == "64") ? 8
                                : type.size() >= 2 && (type.substr(type.size() - 2) == "32") ? 4
                                : type.size() >= 2 && (type.substr(type.size() - 2) == "16") ? 2
                                : type != "String" ? 1 : -1;
        const long long ncomp = comps.empty() ? 1 : std::strtoll(comps.c_str(), nullptr, 10);
        if (width > 0) {
          if (section == "Points" || section == "PointData") expected = points * ncomp * width;
          else if (section == "CellData") expected = cells * ncomp * width;
          else if (section == "Cells" && array == "connectivity") expected = 8 * cells * width;  // hexahedra only
          else if (section == "Cells") expected = cells * width;                               // offsets, types
        }
        check_block(section == "Cells" && array == "connectivity" ? label + "(8 points per cell: only hexahedra are read) " : label,
                    static_cast<std::size_t>(v), expected);
      }
    }
  }
  if (pieces != 1) throw InputError(name + std::to_string(pieces) + " <Piece> elements, expected one");
}

// Collects VTK's error messages instead of letting it print them.
class VtkErrors : public vtkCommand {
 public:
  static VtkErrors* New() { return new VtkErrors; }
  void Execute(vtkObject*, unsigned long, void* data) override {
    if (message.empty() && data) {
      message = static_cast<const char*>(data);
      if (const auto nl = message.find('\n'); nl != std::string::npos) message.resize(nl);
    }
  }
  std::string message;
};

}  // namespace

HexMesh read_vtu(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path.string() + ": mesh file does not exist");
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError(path.string() + ": mesh file is not a regular file");
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path.string() + ": cannot open the mesh file");
    std::ostringstream buf;
    buf << in.rdbuf();
    bytes = buf.str();
  }
  check_vtu_header(path, bytes);
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  // VTK would print its own multi-line diagnostics; we report one clear line instead.
  vtkObject::GlobalWarningDisplayOff();
  vtkNew<VtkErrors> errors;
  reader->AddObserver(vtkCommand::ErrorEvent, errors);
  reader->ReadFromInputStringOn();
  reader->SetInputString(bytes);
  reader->Update();
  if (!errors->message.empty())
    throw InputError(path.string() + ": not a readable .vtu mesh (VTK: " + errors->message + ")");
  vtkUnstructuredGrid* grid = reader->GetOutput();
  if (!grid || grid->GetNumberOfPoints() == 0 || !grid->GetPoints())
    throw InputError(path.string() + ": not a readable .vtu mesh (no points)");
  const std::string bad = path.string() + ": not a usable .vtu mesh: ";
  HexMesh m;
  const vtkIdType np = grid->GetNumberOfPoints(), nc = grid->GetNumberOfCells();
  if (nc > 0 && (!grid->GetCells() || grid->GetCells()->GetNumberOfCells() != nc))
    throw InputError(bad + "the cell arrays do not hold NumberOfCells cells");
  for (vtkIdType i = 0; i < np; ++i) {
    double p[3];
    grid->GetPoint(i, p);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
      throw InputError(bad + "point " + std::to_string(i) + " has a non-finite coordinate");
    m.x.push_back(p[0]);
    m.y.push_back(p[1]);
    m.z.push_back(p[2]);
  }
  for (vtkIdType c = 0; c < nc; ++c) {
    if (grid->GetCellType(c) != VTK_HEXAHEDRON)
      throw InputError(path.string() + ": cell " + std::to_string(c) + " is not a hexahedron");
    vtkIdType npts = 0;
    const vtkIdType* pts = nullptr;
    grid->GetCellPoints(c, npts, pts);
    if (npts != 8 || !pts) throw InputError(bad + "cell " + std::to_string(c) + " has " + std::to_string(npts) + " points, not 8");
    for (int i = 0; i < 8; ++i) {
      if (pts[i] < 0 || pts[i] >= np)
        throw InputError(bad + "cell " + std::to_string(c) + " refers to point " + std::to_string(pts[i]) + " (the file has " +
                         std::to_string(np) + ")");
      m.connectivity.push_back(static_cast<Index>(pts[i]));
    }
  }
  // Every array used must hold one value per point or per cell.
  auto sized = [&](vtkAbstractArray* a, vtkIdType count, const char* what) {
    if (a->GetNumberOfTuples() != count || a->GetNumberOfComponents() < 1)
      throw InputError(bad + what + " array '" + (a->GetName() ? a->GetName() : "") + "' holds " +
                       std::to_string(a->GetNumberOfTuples()) + " values, expected " + std::to_string(count));
  };
  m.block.assign(nc, 0);
  if (auto* b = vtkIntArray::SafeDownCast(grid->GetCellData()->GetArray("block"))) {
    sized(b, nc, "cell");
    for (vtkIdType c = 0; c < nc; ++c) {
      const int id = b->GetValue(c);
      if (id < 0 || id > 1000) throw InputError(bad + "cell " + std::to_string(c) + " has block id " + std::to_string(id) + " (0 to 1000)");
      m.block[c] = id;
    }
  }
  if (auto* names = vtkStringArray::SafeDownCast(grid->GetFieldData()->GetAbstractArray("block_names"))) {
    for (vtkIdType i = 0; i < names->GetNumberOfValues(); ++i) m.block_names.push_back(names->GetValue(i));
  }
  const int nblocks = nc ? *std::max_element(m.block.begin(), m.block.end()) + 1 : 0;
  while (static_cast<int>(m.block_names.size()) < nblocks) m.block_names.push_back("block" + std::to_string(m.block_names.size()));
  vtkPointData* pd = grid->GetPointData();
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a) {
    const char* name = pd->GetArrayName(a);
    vtkDataArray* arr = pd->GetArray(a);
    if (!name || !arr) continue;
    const std::string n = name;
    if (n == "span_coordinate" || n == "chord_coordinate") {
      sized(arr, np, "point");
      auto& f = m.point_fields[n];
      for (vtkIdType i = 0; i < np; ++i) f.push_back(arr->GetComponent(i, 0));
      continue;
    }
    if (n.rfind("nodeset_", 0) != 0) continue;
    sized(arr, np, "point");
    auto& set = m.node_sets[n.substr(8)];
    for (vtkIdType i = 0; i < np; ++i)
      if (arr->GetComponent(i, 0) != 0.0) set.push_back(static_cast<Index>(i));
  }
  vtkCellData* cd = grid->GetCellData();
  for (int a = 0; a < cd->GetNumberOfArrays(); ++a) {
    const char* name = cd->GetArrayName(a);
    vtkDataArray* arr = cd->GetArray(a);
    if (!name || !arr || std::string(name).rfind("faceset_", 0) != 0) continue;
    sized(arr, nc, "cell");
    auto& set = m.face_sets[std::string(name).substr(8)];
    for (vtkIdType c = 0; c < nc; ++c) {
      const double v = arr->GetComponent(c, 0);
      if (!(v >= 0 && v < 64)) throw InputError(bad + "cell " + std::to_string(c) + " of '" + name + "' holds " + std::to_string(v) + " (face bits 0 to 63)");
      const int bits = static_cast<int>(v);
      for (int f = 0; f < 6; ++f)
        if (bits >> f & 1) set.push_back({static_cast<Index>(c), f});
    }
  }
  try {
    m.validate();
  } catch (const InputError& e) {
    throw InputError(path.string() + ": " + e.what());
  }
  return m;
}

void write_vtu(const std::filesystem::path& path, const HexMesh& mesh, const std::vector<double>& x,
               const std::vector<double>& y, const std::vector<double>& z, const std::vector<VtuField>& fields,
               const std::vector<int>& element_color) {
  vtkNew<vtkUnstructuredGrid> grid;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(mesh.num_nodes());
  for (Index i = 0; i < mesh.num_nodes(); ++i) points->SetPoint(i, x[i], y[i], z[i]);
  grid->SetPoints(points);
  grid->Allocate(mesh.num_elements());
  for (Index e = 0; e < mesh.num_elements(); ++e) {
    vtkIdType ids[8];
    for (int i = 0; i < 8; ++i) ids[i] = mesh.element_nodes(e)[i];
    grid->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
  }
  vtkNew<vtkIntArray> block;
  block->SetName("block");
  for (int b : mesh.block) block->InsertNextValue(b);
  grid->GetCellData()->AddArray(block);
  vtkNew<vtkStringArray> names;
  names->SetName("block_names");
  for (const auto& n : mesh.block_names) names->InsertNextValue(n);
  grid->GetFieldData()->AddArray(names);
  if (!element_color.empty()) {
    vtkNew<vtkIntArray> color;
    color->SetName("color");
    for (int c : element_color) color->InsertNextValue(c);
    grid->GetCellData()->AddArray(color);
  }
  for (const auto& [name, ids] : mesh.node_sets) {
    vtkNew<vtkIntArray> a;
    a->SetName(("nodeset_" + name).c_str());
    a->SetNumberOfValues(mesh.num_nodes());
    a->Fill(0);
    for (Index i : ids) a->SetValue(i, 1);
    grid->GetPointData()->AddArray(a);
  }
  for (const auto& [name, faces] : mesh.face_sets) {
    vtkNew<vtkIntArray> a;
    a->SetName(("faceset_" + name).c_str());
    a->SetNumberOfValues(mesh.num_elements());
    a->Fill(0);
    for (const FaceRef& f : faces) a->SetValue(f.element, a->GetValue(f.element) | (1 << f.face));
    grid->GetCellData()->AddArray(a);
  }
  for (const auto& [name, values] : mesh.point_fields) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name.c_str());
    a->SetNumberOfValues(mesh.num_nodes());
    for (Index i = 0; i < mesh.num_nodes(); ++i) a->SetValue(i, values[i]);
    grid->GetPointData()->AddArray(a);
  }
  for (const VtuField& f : fields) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(f.name.c_str());
    a->SetNumberOfComponents(f.components);
    const vtkIdType n = f.point_data ? mesh.num_nodes() : mesh.num_elements();
    a->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n * f.components; ++i) a->SetValue(i, (*f.values)[i]);
    if (f.point_data)
      grid->GetPointData()->AddArray(a);
    else
      grid->GetCellData()->AddArray(a);
  }
  // VTK writes to memory; the bytes then go to disk by write_file_atomic, which checks every write (VTK's own file
  // output returned success on a full disk and left a truncated file).
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  vtkNew<VtkErrors> errors;
  writer->AddObserver(vtkCommand::ErrorEvent, errors);
  writer->WriteToOutputStringOn();
  writer->SetInputData(grid);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetCompressorTypeToZLib();
  if (writer->Write() != 1 || !errors->message.empty())
    throw OutputError(path.string() + ": VTK could not write the mesh" +
                      (errors->message.empty() ? std::string() : " (" + errors->message + ")"));
  write_file_atomic(path, writer->GetOutputString());
}

void write_pvd(const std::filesystem::path& path, const std::vector<std::pair<double, std::string>>& entries) {
  std::ostringstream s;
  s.precision(12);
  s << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, file] : entries) s << "    <DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << file << "\"/>\n";
  s << "  </Collection>\n</VTKFile>\n";
  write_text_file(path, s.str());
}

}  // namespace tamale
