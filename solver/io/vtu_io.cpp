// VTK-backed mesh and field I/O.
#include "solver/io/vtu_io.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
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
#include <sstream>

#include "solver/core/error.hpp"
#include "solver/io/atomic_file.hpp"

namespace tamale {

HexMesh read_vtu(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw InputError(path.string() + ": mesh file does not exist");
  vtkNew<vtkXMLUnstructuredGridReader> reader;
  // VTK would print its own multi-line diagnostics; we report one clear line instead.
  vtkObject::GlobalWarningDisplayOff();
  if (!reader->CanReadFile(path.c_str())) throw InputError(path.string() + ": not a VTK XML unstructured-grid (.vtu) file");
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkUnstructuredGrid* grid = reader->GetOutput();
  if (!grid || grid->GetNumberOfPoints() == 0) throw InputError(path.string() + ": not a readable .vtu mesh");
  HexMesh m;
  const vtkIdType np = grid->GetNumberOfPoints(), nc = grid->GetNumberOfCells();
  for (vtkIdType i = 0; i < np; ++i) {
    double p[3];
    grid->GetPoint(i, p);
    m.x.push_back(p[0]);
    m.y.push_back(p[1]);
    m.z.push_back(p[2]);
  }
  for (vtkIdType c = 0; c < nc; ++c) {
    if (grid->GetCellType(c) != VTK_HEXAHEDRON)
      throw InputError(path.string() + ": cell " + std::to_string(c) + " is not a hexahedron");
    vtkIdType npts;
    const vtkIdType* pts;
    grid->GetCellPoints(c, npts, pts);
    for (int i = 0; i < 8; ++i) m.connectivity.push_back(static_cast<Index>(pts[i]));
  }
  m.block.assign(nc, 0);
  if (auto* b = vtkIntArray::SafeDownCast(grid->GetCellData()->GetArray("block")))
    for (vtkIdType c = 0; c < nc; ++c) m.block[c] = b->GetValue(c);
  if (auto* names = vtkStringArray::SafeDownCast(grid->GetFieldData()->GetAbstractArray("block_names"))) {
    for (vtkIdType i = 0; i < names->GetNumberOfValues(); ++i) m.block_names.push_back(names->GetValue(i));
  }
  const int nblocks = nc ? *std::max_element(m.block.begin(), m.block.end()) + 1 : 0;
  while (static_cast<int>(m.block_names.size()) < nblocks) m.block_names.push_back("block" + std::to_string(m.block_names.size()));
  vtkPointData* pd = grid->GetPointData();
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a) {
    const char* name = pd->GetArrayName(a);
    if (!name) continue;
    vtkDataArray* arr = pd->GetArray(a);
    if (std::string(name) == "span_coordinate" || std::string(name) == "chord_coordinate") {
      auto& f = m.point_fields[name];
      for (vtkIdType i = 0; i < np; ++i) f.push_back(arr->GetTuple1(i));
      continue;
    }
    if (std::string(name).rfind("nodeset_", 0) != 0) continue;
    auto& set = m.node_sets[std::string(name).substr(8)];
    for (vtkIdType i = 0; i < np; ++i)
      if (arr->GetTuple1(i) != 0.0) set.push_back(static_cast<Index>(i));
  }
  vtkCellData* cd = grid->GetCellData();
  for (int a = 0; a < cd->GetNumberOfArrays(); ++a) {
    const char* name = cd->GetArrayName(a);
    if (!name || std::string(name).rfind("faceset_", 0) != 0) continue;
    vtkDataArray* arr = cd->GetArray(a);
    auto& set = m.face_sets[std::string(name).substr(8)];
    for (vtkIdType c = 0; c < nc; ++c) {
      const int bits = static_cast<int>(arr->GetTuple1(c));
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
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  const std::string tmp = temp_path(path).string();
  writer->SetFileName(tmp.c_str());
  writer->SetInputData(grid);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetCompressorTypeToZLib();
  if (writer->Write() != 1) throw SimulationError(path.string() + ": VTK could not write the file");
  commit_file(path);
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
