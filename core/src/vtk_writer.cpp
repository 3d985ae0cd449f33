#include "interlock/core/vtk_writer.hpp"

#include "interlock/core/atomic_file.hpp"
#include "interlock/core/error.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

namespace interlock {
namespace {

vtkNew<vtkDoubleArray> make_array(const PointField& f, size_t n, const std::string& path) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(f.name.c_str());
  a->SetNumberOfComponents(f.components);
  if (f.values.size() != n * static_cast<size_t>(f.components))
    fail(path, "internal: field " + f.name + " has the wrong size");
  a->SetNumberOfTuples(static_cast<vtkIdType>(n));
  for (size_t i = 0; i < f.values.size(); ++i)
    a->SetValue(static_cast<vtkIdType>(i), f.values[i]);
  return a;
}

} // namespace

void write_vtp(const std::string& path, const PolyData& d) {
  AtomicPath out(path);
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(static_cast<vtkIdType>(d.points.size()));
  for (size_t i = 0; i < d.points.size(); ++i)
    pts->SetPoint(static_cast<vtkIdType>(i), d.points[i].data());
  vtkNew<vtkPolyData> poly;
  poly->SetPoints(pts);
  vtkNew<vtkCellArray> verts;
  for (size_t i = 0; i < d.points.size(); ++i) {
    const vtkIdType id = static_cast<vtkIdType>(i);
    verts->InsertNextCell(1, &id);
  }
  vtkNew<vtkCellArray> lines;
  for (const auto& l : d.lines) {
    const vtkIdType ids[2] = {l[0], l[1]};
    lines->InsertNextCell(2, ids);
  }
  vtkNew<vtkCellArray> tris;
  for (const auto& t : d.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    tris->InsertNextCell(3, ids);
  }
  // Cell data covers verts, then lines, then triangles: line fields are padded with zeros.
  poly->SetVerts(verts);
  poly->SetLines(lines);
  poly->SetPolys(tris);
  for (const auto& f : d.point_fields)
    poly->GetPointData()->AddArray(make_array(f, d.points.size(), path));
  for (const auto& f : d.line_fields) {
    PointField padded{f.name, std::vector<double>(d.points.size() * f.components, 0.0),
                      f.components};
    padded.values.insert(padded.values.end(), f.values.begin(), f.values.end());
    padded.values.resize(padded.values.size() + d.triangles.size() * f.components, 0.0);
    poly->GetCellData()->AddArray(
        make_array(padded, d.points.size() + d.lines.size() + d.triangles.size(), path));
  }
  vtkNew<vtkXMLPolyDataWriter> w;
  w->SetFileName(out.tmp().c_str());
  w->SetInputData(poly);
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOff();
  if (w->Write() != 1)
    fail(path, "VTK writer failed");
  out.commit();
}

PolyData specimen_polydata(const Specimen& s) {
  PolyData d;
  const auto& sp = s.spheres;
  d.points = sp.pos;
  PointField radius{"radius", sp.radius, 1};
  PointField element{"element", {}, 1}, kind{"kind", {}, 1}, family{"family", {}, 1},
      u{"u", {}, 1}, lateral{"lateral", {}, 1}, edge{"edge", {}, 1}, layer{"layer", {}, 1},
      clamp{"clamp", {}, 1};
  for (const auto& t : sp.tag) {
    element.values.push_back(t.element);
    kind.values.push_back(static_cast<double>(t.kind));
    family.values.push_back(static_cast<double>(t.family));
    u.values.push_back(t.u);
    lateral.values.push_back(t.lateral);
    edge.values.push_back(t.edge);
    layer.values.push_back(static_cast<double>(t.layer));
    clamp.values.push_back(t.clamp);
  }
  d.point_fields = {radius, element, kind, family, u, lateral, edge, layer, clamp};
  d.lines = s.bonds.pair;
  PointField cls{"bond_class", {}, 1};
  for (auto c : s.bonds.cls)
    cls.values.push_back(static_cast<double>(c));
  d.line_fields = {cls, PointField{"d0", s.bonds.d0, 1}};
  return d;
}

} // namespace interlock
