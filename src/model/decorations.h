// Translates Simbody's DecorativeGeometry into plain Primitives in frame 0 (a
// DecorativeGeometryImplementation visitor), so the renderer draws whatever the model carries.
#pragma once

#include <Simbody.h>

#include <vector>

#include "core/primitive.h"

namespace hummingbird {

// Appends one Primitive per decoration; X_0B is the transform of the body the decoration is on.
void append_primitives(const SimTK::DecorativeGeometry& g, const SimTK::Transform& X_0B,
                       std::vector<Primitive>& out);

}  // namespace hummingbird
