#include "vbi/vehicle/vehicle_state.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "vbi/mbd/geometry.hpp"
#include "vbi/mbd/partition.hpp"

namespace vbi {
namespace {

constexpr double kRelativePerturbation = 1e-7;

// One road value under a wheel: 0 w, 1 ∂w/∂x, 2 ẇ, 3 u̇.
double& road_value(WheelContact& c, int k) {
  switch (k) {
    case 0: return c.w;
    case 1: return c.slope;
    case 2: return c.w_rate;
    default: return c.u_rate;
  }
}

}  // namespace

VehicleState::VehicleState(const VehicleModel& m, std::string vehicle_name, const mbd::State& initial)
    : name(std::move(vehicle_name)),
      model(m.model),
      wheels(m.wheels),
      static_start(m.static_start),
      newton(m.newton),
      repartition(m.repartition),
      rank_threshold(m.rank_threshold),
      ni(m.ni),
      rigid_static_N_per_m(m.rigid_static_N_per_m),
      dynamics(std::make_unique<mbd::PartitionedDynamics>(m.model, m.initial_partition, initial, m.newton)),
      external(Eigen::VectorXd::Zero(mbd::coordinate_count(m.model))),
      qddi(Eigen::VectorXd::Zero(m.ni)),
      contact(m.wheels.size()) {
  dynamics->extrapolate_warm_start(true);
}

void VehicleState::configure(double t, const mbd::ConstVecRef& z) {
  dynamics->solve_configuration(t, z.head(ni), z.tail(ni));
}

void VehicleState::read_wheel_centres() {
  const Eigen::VectorXd& q = dynamics->q();
  const Eigen::VectorXd& qd = dynamics->qd();
  for (std::size_t i = 0; i < wheels.size(); ++i) {
    const Eigen::Index k = mbd::coordinate_index(wheels[i].body, mbd::Coordinate::X);
    WheelContact& c = contact[i];
    c.x_m = q[k];
    c.y_m = q[k + 1];
    c.vx = qd[k];
    c.vy = qd[k + 1];
    c.omega = qd[k + 2];
  }
}

void VehicleState::update_contacts() {
  for (std::size_t i = 0; i < wheels.size(); ++i) update_contact_forces(wheels[i], rigid_static_N_per_m, contact[i]);
}

void VehicleState::contact_loads(bool drive) {
  external.setZero();
  for (std::size_t i = 0; i < wheels.size(); ++i) add_wheel_loads(wheels[i], contact[i], drive, external);
}

void VehicleState::accelerate(double t, mbd::VecRef zdot, bool drive) {
  contact_loads(drive);
  dynamics->solve_accelerations(t, external, qddi);
  rates(zdot);
}

void VehicleState::rates(mbd::VecRef zdot) const {
  mbd::gather(dynamics->qd(), dynamics->partition().independent, zdot.head(ni));
  zdot.tail(ni) = qddi;
}

Eigen::VectorXd VehicleState::pack() const {
  Eigen::VectorXd z(2 * ni);
  z.head(ni) = mbd::gather(dynamics->q(), dynamics->partition().independent);
  z.tail(ni) = mbd::gather(dynamics->qd(), dynamics->partition().independent);
  return z;
}

void VehicleState::jacobian(double t, const mbd::ConstVecRef& z, const mbd::ConstVecRef& zdot,
                            const VehicleJacobianScales& scales, bool drive, Eigen::MatrixXd& a, Eigen::MatrixXd& bs,
                            Eigen::MatrixXd& cz, Eigen::MatrixXd& ds) {
  const Eigen::Index nz = 2 * ni;
  const auto nw = static_cast<Eigen::Index>(wheels.size());
  a.resize(nz, nz);
  bs.setZero(nz, 4 * nw);
  cz.resize(2 * nw, nz);
  ds.setZero(2 * nw, 4 * nw);
  const std::vector<WheelContact> base = contact;
  Eigen::VectorXd f0(2 * nw), f(2 * nw), zd(nz), zp(nz);
  for (Eigen::Index i = 0; i < nw; ++i) {
    f0(2 * i) = base[static_cast<std::size_t>(i)].normal_N;
    f0(2 * i + 1) = base[static_cast<std::size_t>(i)].tangential_N;
  }
  auto forces = [&](Eigen::VectorXd& out) {
    for (Eigen::Index i = 0; i < nw; ++i) {
      out(2 * i) = contact[static_cast<std::size_t>(i)].normal_N;
      out(2 * i + 1) = contact[static_cast<std::size_t>(i)].tangential_N;
    }
  };
  // Road columns first, at the configuration already solved.
  if (scales.on_deck_columns) {
    for (Eigen::Index i = 0; i < nw; ++i) {
      const auto wi = static_cast<std::size_t>(i);
      if (!base[wi].on_beam) continue;
      const double typical[4] = {scales.length_m, 1e-4, scales.rate_m_per_s, wheels[wi].slip_velocity_m_per_s};
      for (int k = 0; k < 4; ++k) {
        double& value = road_value(contact[wi], k);
        const double sigma = kRelativePerturbation * std::max(std::abs(value), typical[k]);
        value += sigma;
        update_contacts();
        accelerate(t, zd, drive);
        forces(f);
        bs.col(4 * i + k) = (zd - zdot) / sigma;
        ds.col(4 * i + k) = (f - f0) / sigma;
        contact[wi] = base[wi];
      }
    }
  }
  // State columns, with the road's values held (the contact point's motion along the beam,
  // and along the road's profile, is left out of J). The rates first: their configuration solve
  // starts at the solved configuration and stays there, so the reduced mass matrix and its
  // factor are kept (PartitionedDynamics); then the positions, each from the one before.
  for (Eigen::Index k = 0; k < nz; ++k) {
    const Eigen::Index c = k < ni ? ni + k : k - ni;
    zp = z;
    const double sigma = kRelativePerturbation * std::max(std::abs(z(c)), scales.state(c));
    zp(c) += sigma;
    configure(t, zp);
    read_wheel_centres();
    for (std::size_t i = 0; i < base.size(); ++i) {
      WheelContact& w = contact[i];
      w.w = base[i].w;
      w.slope = base[i].slope;
      w.w_rate = base[i].w_rate;
      w.u_rate = base[i].u_rate;
      w.profile_curvature = base[i].profile_curvature;
    }
    update_contacts();
    accelerate(t, zd, drive);
    forces(f);
    a.col(c) = (zd - zdot) / sigma;
    cz.col(c) = (f - f0) / sigma;
  }
}

}  // namespace vbi
