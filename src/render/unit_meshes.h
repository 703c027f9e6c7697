// The unit meshes of the OSMesa renderer (renderer.cc), each drawn by GL calls into the current
// display list: the renderer scales them to a primitive's size in the primitive's own frame.
#pragma once

namespace hummingbird {

void build_cylinder();  // Radius 1, y from -1 to 1, with caps.
void build_sphere();    // Radius 1.
void build_cube();      // Half-size 1: from -1 to 1 along each axis.
void build_cone();      // Base radius 1 at y = 0, apex at y = 1.

}  // namespace hummingbird
