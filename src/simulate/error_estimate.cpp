#include "vbi/simulate/error_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vbi {

std::optional<double> pooled_observed_order(std::span<const MeshTriple> triples) {
  double coarse = 0.0, fine = 0.0;
  for (const MeshTriple& t : triples) {
    if (!(t.scale > 0.0) || !std::isfinite(t.coarse) || !std::isfinite(t.middle) || !std::isfinite(t.fine)) continue;
    coarse += std::abs(t.middle - t.coarse) / t.scale;
    fine += std::abs(t.fine - t.middle) / t.scale;
  }
  if (!(coarse > 0.0) || !(fine > 0.0)) return std::nullopt;
  return std::log2(coarse / fine);
}

double richardson_extrapolate(std::span<const double> v, double order) {
  if (v.size() < 2 || v.size() > 3) throw std::invalid_argument("richardson_extrapolate: two or three values");
  if (!(order > 0.0)) throw std::invalid_argument("richardson_extrapolate: the order must be > 0");
  const double finest = v[v.size() - 1], next = v[v.size() - 2];
  return finest + (finest - next) / (std::exp2(order) - 1.0);
}

MeshOrder mesh_order(std::span<const MeshTriple> triples, std::size_t meshes) {
  MeshOrder m;
  if (meshes < 3) return m;
  m.observed = pooled_observed_order(triples);
  m.order_observed = m.observed.has_value();
  m.order = std::clamp(m.observed.value_or(max_observed_order), min_observed_order, max_observed_order);
  return m;
}

const char* order_source(const MeshOrder& order, std::size_t meshes) {
  if (order.order_observed) return "observed";
  return meshes == 3 ? "converged" : "known";
}

bool exceeds_tolerance(double error, double value, double tolerance) {
  constexpr double rounding = 4.0 * std::numeric_limits<double>::epsilon();
  const double of = std::abs(value);
  return of > 0.0 && error > tolerance * of * (1.0 + rounding);
}

QuantityError quantity_error(std::span<const double> v, double order, double tight_value, double full_model_value) {
  QuantityError q;
  q.extrapolated = richardson_extrapolate(v, order);
  q.mesh_error = std::abs(v.front() - q.extrapolated);
  q.tolerance_error = std::abs(v.front() - tight_value);
  q.modes_error = std::abs(v.front() - full_model_value);
  q.error = q.mesh_error + q.tolerance_error + q.modes_error;
  return q;
}

}  // namespace vbi
