// VehicleBridgeModel: the spec checked, the beam and road built, each vehicle's model with its
// wheel locks and initial partition, the layout of y, the tolerance scales and the probes.

#include "vbi/simulate/vehicle_bridge_model.hpp"

#include "vehicle_internal.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>


namespace vbi {

using namespace vehicle_detail;

VehicleBridgeModel::~VehicleBridgeModel() = default;

VehicleBridgeModel::VehicleBridgeModel(const VehicleSimulationSpec& spec) : spec_(spec) {
  check_spec(spec_);
  total_weight_N_ = total_weight(spec_);
  if (!spec_.rigid_bridge) {
    beam_ = std::make_unique<BeamDynamics>(*spec_.beam, spec_.reduction, beam_probe_list(spec_.probes),
                                           bridge_load_scale(spec_, spec_.beam->length_m()));
    n_ = beam_->n();
    nodes_ = spec_.beam->node_x();
  }
  road_ = std::make_unique<Road>(beam_.get(), spec_.beam->length_m(), spec_.road_profile);
  Eigen::Index offset = 2 * n_;
  vehicles_.reserve(spec_.vehicles.size());
  for (const VehicleSpec& vs : spec_.vehicles) {
    mbd::State initial;
    VehicleModel built = build_vehicle_model(vs, initial);
    // An identical vehicle built before (a train's equal coaches) serves this one too; its
    // initial state stays its own.
    std::shared_ptr<const VehicleModel> shared;
    for (const auto& earlier : vehicles_) {
      if (same_vehicle_model(*earlier, built)) {
        shared = earlier;
        break;
      }
    }
    if (!shared) {
      shared = std::make_shared<const VehicleModel>(std::move(built));
      ++distinct_models_;
    }
    vehicles_.push_back(std::move(shared));
    initial_.push_back(std::move(initial));
    offsets_.push_back(offset);
    first_wheels_.push_back(wheel_count_);
    offset += 2 * vehicles_.back()->ni;
    wheel_count_ += vs.wheels.size();
  }
  size_ = offset;
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    for (std::size_t i = 0; i < vehicles_[k]->wheels.size(); ++i) {
      if (is_rigid(vehicles_[k]->wheels[i].law)) rigid_wheels_.emplace_back(k, i);
    }
  }
  if (!rigid_wheels_.empty() &&
      (spec_.integrator.method == IntegrationMethod::Bdf || spec_.integrator.method == IntegrationMethod::GeneralizedAlpha) &&
      spec_.integrator.linear == LinearSolverKind::SystemProvided) {
    throw std::invalid_argument(
        "rigid wheel contact couples the wheel forces algebraically, which vbi's structured Newton solve does not "
        "model: use integrator.linear = \"dense\" with BDF, or the Adams method");
  }
  event_count_ = static_cast<int>(3 * wheel_count_);
  for (const auto& v : vehicles_) {
    for (const WheelSpec& w : v->wheels) event_count_ += w.traction == WheelTraction::FreeRolling ? 0 : 2;
  }
  set_tolerance_scales();
  set_probe_infos();
}

void VehicleBridgeModel::set_tolerance_scales() {
  const double length_scale = beam_ ? beam_->deflection_scale_m() : 1e-3;
  const double rate_scale = length_scale * (beam_ ? beam_->omega1_rad_per_s() : 10.0);
  scales_.resize(size_);
  if (beam_) scales_.head(2 * n_) = beam_->scales();
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    const Eigen::Index ni = vehicles_[k]->ni;
    scales_.segment(offsets_[k], ni).setConstant(length_scale);
    scales_.segment(offsets_[k] + ni, ni).setConstant(rate_scale);
  }
}

void VehicleBridgeModel::set_probe_infos() {
  for (std::size_t index = 0; index < spec_.probes.size(); ++index) {
    const VehicleProbe& p = spec_.probes[index];
    ProbeInfo info;
    info.probe = p.beam;
    switch (p.kind) {
      case VehicleProbeKind::Beam:
        info.quantity = vbi::to_string(p.beam.quantity);
        info.unit = vbi::unit_of(p.beam.quantity);
        info.needs_second_derivative = p.beam.quantity == ProbeQuantity::Acceleration;
        info.deflection = p.beam.quantity == ProbeQuantity::Deflection;
        if (beam_) info.modes_counted = beam_->probe_modes_counted(index);
        break;
      case VehicleProbeKind::Body:
        info.quantity = vbi::to_string(p.body.quantity);
        info.unit = vbi::unit_of(p.body.quantity);
        info.probe.x_m = std::nan("");
        break;
      case VehicleProbeKind::Wheel:
        info.quantity = to_string(p.wheel_quantity);
        info.unit = unit_of(p.wheel_quantity);
        info.probe.x_m = std::nan("");
        break;
    }
    if (p.vehicle >= vehicles_.size()) throw std::invalid_argument(fmt::format("probe '{}': no vehicle {}", p.beam.name, p.vehicle));
    infos_.push_back(info);
  }
}

}  // namespace vbi
