#pragma once
// The structure and what rides on it at one output time, for animation output (VTK series).
// Geometry only: positions in the plane of the model (x along the beam, y up), SI.

#include <string>
#include <vector>

namespace vbi {

struct Snapshot {
  double t_s = 0.0;
  /// Beam nodes: reference x and the displacements there (u along, w up). A modal beam gives
  /// the modal part (no static correction).
  std::vector<double> beam_x_m, beam_u_m, beam_w_m;
  /// A point of what moves: a vehicle body's centre of mass, or a moving force or mass.
  struct Body {
    std::string name;  ///< "car.sprung", "force 0", "mass"
    double x_m = 0.0, y_m = 0.0, phi_rad = 0.0;
    double radius_m = 0.0;  ///< wheels: R; 0 otherwise
  };
  std::vector<Body> bodies;
  /// Lines between two points (springs, dampers, links): global end points.
  struct Segment {
    double x0_m = 0.0, y0_m = 0.0, x1_m = 0.0, y1_m = 0.0;
  };
  std::vector<Segment> segments;
};

}  // namespace vbi
