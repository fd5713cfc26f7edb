// SPDX-License-Identifier: MIT
// formwork::Mesh -> vtkPolyData. The engine's arrays are row-major `#V x 3` and `#F x 3`, the
// same layout as VTK's tuple arrays, so the data is copied in bulk instead of point by point.
#include "mesh_to_vtk.h"

#include <algorithm>

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>

#include "formwork/geometry.h"

namespace formwork_gui {

vtkSmartPointer<vtkPolyData> MeshToPolyData(const formwork::Mesh& mesh) {
  const formwork::Positions positions = mesh.positions();
  const formwork::FaceIndices faces = mesh.faces();
  const vtkIdType num_vertices = positions.rows();
  const vtkIdType num_faces = faces.rows();

  // Double precision, as in the engine: architectural meshes may sit far from the origin.
  vtkNew<vtkDoubleArray> coordinates;
  coordinates->SetNumberOfComponents(3);
  coordinates->SetNumberOfTuples(num_vertices);
  std::copy(positions.data(), positions.data() + 3 * num_vertices, coordinates->GetPointer(0));
  vtkNew<vtkPoints> points;
  points->SetData(coordinates);

  // VTK 9 stores cells as offsets + connectivity; every cell here is a triangle.
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfValues(num_faces + 1);
  for (vtkIdType f = 0; f <= num_faces; ++f) offsets->SetValue(f, 3 * f);
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(3 * num_faces);
  std::copy(faces.data(), faces.data() + 3 * num_faces, connectivity->GetPointer(0));
  vtkNew<vtkCellArray> triangles;
  triangles->SetData(offsets, connectivity);

  // Single precision is plenty for shading and is what the OpenGL mapper uploads anyway.
  const Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> vertex_normals =
      formwork::VertexNormals(mesh);
  vtkNew<vtkFloatArray> normals;
  normals->SetName("Normals");
  normals->SetNumberOfComponents(3);
  normals->SetNumberOfTuples(num_vertices);
  std::copy(vertex_normals.data(), vertex_normals.data() + 3 * num_vertices,
            normals->GetPointer(0));

  auto poly_data = vtkSmartPointer<vtkPolyData>::New();
  poly_data->SetPoints(points);
  poly_data->SetPolys(triangles);
  poly_data->GetPointData()->SetNormals(normals);
  return poly_data;
}

}  // namespace formwork_gui
