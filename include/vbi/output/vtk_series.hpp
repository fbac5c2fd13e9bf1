#pragma once
// Animation output for ParaView: at each history row, the deformed beam (a polyline of its
// nodes with the displacement vector (u, w, 0) as point data: "Warp By Vector" scales it) and
// what rides on it (body centres as vertices with phi and wheel radius, springs and links as
// lines) as VTK XML unstructured grids DIR/vtk/beam_NNNNNN.vtu and DIR/vtk/bodies_NNNNNN.vtu,
// indexed by DIR/animation.pvd with their times. Each file is written atomically; the .pvd
// index only by finish(), so an unfinished run has no index that looks complete.

#include <filesystem>
#include <string>
#include <vector>

#include "vbi/simulate/run.hpp"

namespace vbi {

class VtkSeriesWriter final : public HistorySink {
 public:
  /// Rows go on to `inner` (may be null). Creates DIR/vtk (emptied if it exists).
  VtkSeriesWriter(std::filesystem::path result_dir, HistorySink* inner);
  void begin(const std::vector<std::string>& columns) override;
  void row(const std::vector<double>& values) override;
  [[nodiscard]] bool wants_snapshots() const override { return true; }
  void snapshot(const Snapshot& s) override;
  /// Writes DIR/animation.pvd. Throws std::runtime_error on an I/O error.
  void finish();
  [[nodiscard]] std::size_t frames() const { return times_.size(); }

 private:
  std::filesystem::path dir_;
  HistorySink* inner_;
  std::vector<double> times_;
  std::vector<bool> has_bodies_;
};

/// The VTK XML text of one snapshot's beam and bodies (exposed for tests).
[[nodiscard]] std::string vtu_beam(const Snapshot& s);
[[nodiscard]] std::string vtu_bodies(const Snapshot& s);

}  // namespace vbi
