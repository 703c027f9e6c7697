// The camera as plain maths, no OpenGL: where it is, what it looks at, its view and projection
// matrices (the ones the renderer loads into GL), and the pixel a point of frame 0 lands on. The
// movie's camera planning (src/app/movie_view.cc) and the renderer both use these, so a planned
// framing is exactly what gets drawn.
#pragma once

#include <Eigen/Dense>
#include <vector>

namespace hummingbird {

struct Camera {
  Eigen::Vector3d eye{-2, -2, -2};  // Frame 0 (m).
  Eigen::Vector3d target{0, 0, 0};  // Frame 0 (m).
  Eigen::Vector3d up{0, 0, -1};     // Frame 0 is z down.
  double fov_y_deg = 40;
};

// World to eye coordinates (GL's convention: looking along -z, y up on screen).
Eigen::Matrix4d view_matrix(const Camera& c);
// Eye to clip coordinates for a picture of this width / height.
Eigen::Matrix4d projection_matrix(const Camera& c, double aspect);
// Pixel coordinates (x right, y down, origin top left) of a point of frame 0 in a width x height
// picture; a point behind the camera gives non-finite or mirrored values (check depth first).
Eigen::Vector2d project(const Camera& c, int width, int height, const Eigen::Vector3d& p_in0);
// Distance of a point in front of the camera along its view direction (m); negative behind it.
double depth(const Camera& c, const Eigen::Vector3d& p_in0);

// Unit vector from the default cameras' target to their eye: behind-left and above (z is down).
Eigen::Vector3d default_eye_direction();

// A camera that frames every point given (the whole flight plus the vehicle's size) from above and
// to the side, looking at their centre.
Camera frame_points(const std::vector<Eigen::Vector3d>& points, double margin, double aspect);

}  // namespace hummingbird
