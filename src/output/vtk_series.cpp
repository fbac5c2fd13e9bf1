#include "vbi/output/vtk_series.hpp"

#include <fmt/format.h>

#include "vbi/output/atomic_file.hpp"

namespace vbi {

namespace fs = std::filesystem;

namespace {

// One unstructured grid: points (x, y, 0), cells given by connectivity and VTK cell types
// (1 vertex, 3 line), and named Float64 point arrays of 1 or 3 components.
struct Grid {
  std::vector<double> points;  // x, y, z
  std::vector<long> connectivity, offsets;
  std::vector<int> types;
  struct Array {
    std::string name;
    int components = 1;
    std::vector<double> values;
  };
  std::vector<Array> point_data;

  long add_point(double x, double y) {
    points.insert(points.end(), {x, y, 0.0});
    return static_cast<long>(points.size() / 3) - 1;
  }
  void add_cell(int type, std::initializer_list<long> ids) {
    connectivity.insert(connectivity.end(), ids);
    offsets.push_back(static_cast<long>(connectivity.size()));
    types.push_back(type);
  }
  [[nodiscard]] std::string xml() const {
    std::string x = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
                    "<UnstructuredGrid>\n";
    x += fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", points.size() / 3, types.size());
    x += "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const double v : points) x += fmt::format("{:.17g} ", v);
    x += "\n</DataArray>\n</Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (const long v : connectivity) x += fmt::format("{} ", v);
    x += "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (const long v : offsets) x += fmt::format("{} ", v);
    x += "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (const int v : types) x += fmt::format("{} ", v);
    x += "\n</DataArray>\n</Cells>\n<PointData>\n";
    for (const auto& a : point_data) {
      x += fmt::format("<DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"{}\" format=\"ascii\">\n", a.name,
                       a.components);
      for (const double v : a.values) x += fmt::format("{:.17g} ", v);
      x += "\n</DataArray>\n";
    }
    x += "</PointData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    return x;
  }
};

constexpr int vtk_vertex = 1;
constexpr int vtk_line = 3;

std::string frame_name(const char* what, std::size_t k) { return fmt::format("{}_{:06d}.vtu", what, k); }

}  // namespace

std::string vtu_beam(const Snapshot& s) {
  Grid g;
  Grid::Array displacement{"displacement", 3, {}}, deflection{"deflection", 1, {}};
  for (std::size_t i = 0; i < s.beam_x_m.size(); ++i) {
    const long id = g.add_point(s.beam_x_m[i], 0.0);
    if (id > 0) g.add_cell(vtk_line, {id - 1, id});
    displacement.values.insert(displacement.values.end(), {s.beam_u_m[i], s.beam_w_m[i], 0.0});
    deflection.values.push_back(s.beam_w_m[i]);
  }
  g.point_data = {displacement, deflection};
  return g.xml();
}

std::string vtu_bodies(const Snapshot& s) {
  Grid g;
  Grid::Array phi{"phi", 1, {}}, radius{"radius", 1, {}};
  for (const auto& b : s.bodies) {
    g.add_cell(vtk_vertex, {g.add_point(b.x_m, b.y_m)});
    phi.values.push_back(b.phi_rad);
    radius.values.push_back(b.radius_m);
  }
  for (const auto& l : s.segments) {
    const long a = g.add_point(l.x0_m, l.y0_m), b = g.add_point(l.x1_m, l.y1_m);
    g.add_cell(vtk_line, {a, b});
    phi.values.insert(phi.values.end(), {0.0, 0.0});
    radius.values.insert(radius.values.end(), {0.0, 0.0});
  }
  g.point_data = {phi, radius};
  return g.xml();
}

VtkSeriesWriter::VtkSeriesWriter(fs::path result_dir, HistorySink* inner) : dir_(std::move(result_dir)), inner_(inner) {
  fs::remove_all(dir_ / "vtk");
  fs::remove(dir_ / "animation.pvd");
  fs::create_directories(dir_ / "vtk");
}

void VtkSeriesWriter::begin(const std::vector<std::string>& columns) {
  if (inner_ != nullptr) inner_->begin(columns);
}

void VtkSeriesWriter::row(const std::vector<double>& values) {
  if (inner_ != nullptr) inner_->row(values);
}

void VtkSeriesWriter::snapshot(const Snapshot& s) {
  const std::size_t k = times_.size();
  write_file_atomically(dir_ / "vtk" / frame_name("beam", k), vtu_beam(s));
  const bool bodies = !s.bodies.empty() || !s.segments.empty();
  if (bodies) write_file_atomically(dir_ / "vtk" / frame_name("bodies", k), vtu_bodies(s));
  times_.push_back(s.t_s);
  has_bodies_.push_back(bodies);
}

void VtkSeriesWriter::finish() {
  std::string pvd = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n<Collection>\n";
  for (std::size_t k = 0; k < times_.size(); ++k) {
    pvd += fmt::format("<DataSet timestep=\"{:.17g}\" part=\"0\" file=\"vtk/{}\"/>\n", times_[k], frame_name("beam", k));
    if (has_bodies_[k]) {
      pvd += fmt::format("<DataSet timestep=\"{:.17g}\" part=\"1\" file=\"vtk/{}\"/>\n", times_[k],
                         frame_name("bodies", k));
    }
  }
  pvd += "</Collection>\n</VTKFile>\n";
  write_file_atomically(dir_ / "animation.pvd", pvd);
}

}  // namespace vbi
