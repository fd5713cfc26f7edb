// SPDX-License-Identifier: MIT
#include "tools/view_update.h"

#include <vtkActor.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkRenderWindow.h>

#include "mesh_view.h"

namespace formwork_gui {

void ShowPositions(MeshView& view, const formwork::Mesh& mesh) {
  view.UpdatePositions(mesh);
  RenderView(view);
}

vtkPolyData* ShownPolyData(MeshView& view) {
  auto* mapper = vtkPolyDataMapper::SafeDownCast(view.actor()->GetMapper());
  return mapper != nullptr ? mapper->GetInput() : nullptr;
}

void RenderView(MeshView& view) {
  view.renderWindow()->Render();
  view.update();
}

}  // namespace formwork_gui
