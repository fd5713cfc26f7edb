// SPDX-License-Identifier: MIT
// VTK object factory entry for TrackballStyle (the class is otherwise all in its header).
#include "trackball_style.h"

#include <vtkObjectFactory.h>

namespace formwork_gui {

vtkStandardNewMacro(TrackballStyle);

}  // namespace formwork_gui
