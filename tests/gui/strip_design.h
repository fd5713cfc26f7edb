// SPDX-License-Identifier: MIT
// The small paneling design the GUI tests run: an 8 x 4 m strip, flat on one half and bent on
// the other (z = 0.08 x^2 for x > 0), 4 x 2 panels, so a run gives planes and cylinders.
#pragma once

#include <string>

#include <QString>

namespace formwork_gui {
namespace testing {

// The strip as reference OBJ (the layout grid refined 4 x 4, so every layout vertex is a
// reference vertex), layout OBJ and design JSON in `folder`; returns the design's path.
std::string WriteStripDesign(const QString& folder);

}  // namespace testing
}  // namespace formwork_gui
