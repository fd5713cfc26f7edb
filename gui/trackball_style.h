// SPDX-License-Identifier: MIT
// The viewer's mouse interaction: VTK's trackball camera, without its keyboard shortcuts.
#pragma once

#include <vtkInteractorStyleTrackballCamera.h>

namespace formwork_gui {

/// vtkInteractorStyleTrackballCamera (left drag rotates, middle or Shift+left drag pans,
/// right drag or wheel zooms, Ctrl+left drag spins) with every key binding removed.
/// VTK's defaults would otherwise compete with the window's actions: 'e'/'q' try to quit,
/// '3' toggles stereo, 'w'/'s' switch all actors to wireframe, 'f' flies to a picked point.
/// Keys reach the main window's QActions instead (R resets the view).
class TrackballStyle : public vtkInteractorStyleTrackballCamera {
 public:
  static TrackballStyle* New();
  vtkTypeMacro(TrackballStyle, vtkInteractorStyleTrackballCamera);

  // vtkInteractorStyle::OnChar holds all of VTK's key bindings; OnKeyPress is already empty.
  void OnChar() override {}

 protected:
  TrackballStyle() = default;
  ~TrackballStyle() override = default;

 private:
  TrackballStyle(const TrackballStyle&) = delete;
  void operator=(const TrackballStyle&) = delete;
};

}  // namespace formwork_gui
