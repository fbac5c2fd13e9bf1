// EN 1991-2 rules as transcribed: the HSLM-A trains against Table 6.3 and Figure 6.12, the
// damping of Table 6.6 and §6.4.6.3.1(3), the dynamic factors and the acceleration cut-off.
// Expected values are worked by hand from the code's numbers (shown next to each).

#include <gtest/gtest.h>

#include <cmath>

#include "vbi/rail/damping.hpp"
#include "vbi/rail/dynamic_factors.hpp"
#include "vbi/rail/hslm.hpp"
#include "vbi/rail/lm71.hpp"
#include "vbi/rail/static_train.hpp"
#include "vbi/beam/beam_model.hpp"
#include "vbi/beam/moment_influence_line.hpp"

namespace vbi {
namespace {

TEST(HslmA, EveryTrainHasTwoNPlusFourteenAxlesOfItsTableForce) {
  for (const HslmA& row : hslm_a_table()) {
    const Train t = hslm_a_train(row.number);
    EXPECT_EQ(t.axles.size(), static_cast<std::size_t>(2 * row.intermediate_coaches + 14)) << t.name;
    for (const auto& a : t.axles) EXPECT_EQ(a.force_N, row.axle_force_N) << t.name;
  }
  EXPECT_EQ(hslm_a_train(1).axles.size(), 50u);  // the A1 count
}

TEST(HslmA, TableRowsMatchTheCode) {
  // Table 6.3 (N, D, d, P) for A1, A2, A8 and A10.
  const auto& t = hslm_a_table();
  ASSERT_EQ(t.size(), 10u);
  EXPECT_EQ(t[0].intermediate_coaches, 18); EXPECT_EQ(t[0].coach_length_m, 18.0);
  EXPECT_EQ(t[0].bogie_axle_spacing_m, 2.0); EXPECT_EQ(t[0].axle_force_N, 170e3);
  EXPECT_EQ(t[1].intermediate_coaches, 17); EXPECT_EQ(t[1].coach_length_m, 19.0);
  EXPECT_EQ(t[1].bogie_axle_spacing_m, 3.5); EXPECT_EQ(t[1].axle_force_N, 200e3);
  EXPECT_EQ(t[7].intermediate_coaches, 12); EXPECT_EQ(t[7].coach_length_m, 25.0);
  EXPECT_EQ(t[7].bogie_axle_spacing_m, 2.5); EXPECT_EQ(t[7].axle_force_N, 190e3);
  EXPECT_EQ(t[9].intermediate_coaches, 11); EXPECT_EQ(t[9].coach_length_m, 27.0);
  EXPECT_EQ(t[9].bogie_axle_spacing_m, 2.0); EXPECT_EQ(t[9].axle_force_N, 210e3);
}

TEST(HslmA, AxleSpacingsFollowFigure612) {
  for (const HslmA& row : hslm_a_table()) {
    const Train t = hslm_a_train(row.number);
    const double D = row.coach_length_m, d = row.bogie_axle_spacing_m;
    ASSERT_EQ(t.axles.size(), static_cast<std::size_t>(2 * row.intermediate_coaches + 14)) << t.name;
    std::vector<double> gap;
    for (std::size_t i = 1; i < t.axles.size(); ++i) gap.push_back(t.axles[i].behind_first_m - t.axles[i - 1].behind_first_m);
    const std::size_t n = gap.size();
    // The power car 3, 11, 3; 3.525 across the coupling; the end coach's bogie d; then to the
    // first articulated axle, whose bogie centre is D behind the coupling's midpoint.
    const std::vector<double> head = {3.0, 11.0, 3.0, 3.525, d, D - 3.525 / 2 - 1.5 * d};
    for (std::size_t i = 0; i < head.size(); ++i) {
      EXPECT_NEAR(gap[i], head[i], 1e-12) << t.name << " gap " << i;
      EXPECT_NEAR(gap[n - 1 - i], head[i], 1e-12) << t.name << " mirrored gap " << i;  // the train is symmetric
    }
    // The N + 1 articulated bogies: d within, D − d between (bogie centres D apart).
    for (std::size_t i = head.size(); i < n - head.size(); ++i) {
      const bool within = (i - head.size()) % 2 == 0;
      EXPECT_NEAR(gap[i], within ? d : D - d, 1e-12) << t.name << " gap " << i;
    }
  }
}

TEST(HslmA, AxlePositionsMatchThePublishedCaldintavTrainFiles) {
  // Reference: the HSLM-A axle files shipped with CALDINTAV 3.0 (K. Nguyen, J. M. Goicolea
  // et al., Universidad Politécnica de Madrid; Software Impacts 2024), trains/a01.def and
  // a02.def, printed to 0.1 mm: the same Figure 6.12 read by its authors.
  const Train a1 = hslm_a_train(1);
  const std::vector<double> a1_front = {0.0, 3.0, 14.0, 17.0, 20.525, 22.525, 35.7625, 37.7625, 53.7625};
  for (std::size_t i = 0; i < a1_front.size(); ++i) EXPECT_NEAR(a1.axles[i].behind_first_m, a1_front[i], 5e-5) << i;
  EXPECT_NEAR(a1.axles[43].behind_first_m, 361.7625, 5e-5);
  EXPECT_NEAR(a1.axles[44].behind_first_m, 375.0, 5e-5);
  EXPECT_NEAR(a1.length_m(), 397.525, 5e-5);
  const Train a2 = hslm_a_train(2);
  const std::vector<double> a2_front = {0.0, 3.0, 14.0, 17.0, 20.525, 24.025, 36.0125, 39.5125, 55.0125};
  for (std::size_t i = 0; i < a2_front.size(); ++i) EXPECT_NEAR(a2.axles[i].behind_first_m, a2_front[i], 5e-5) << i;
  EXPECT_NEAR(a2.axles[42].behind_first_m, 374.5, 5e-5);
  EXPECT_NEAR(a2.length_m(), 398.525, 5e-5);
}

TEST(HslmA, NamesResolveCaseInsensitivelyAndAxleMassIsForceOverG) {
  ASSERT_TRUE(builtin_train("hslm-a7"));
  EXPECT_EQ(builtin_train("HSLM-A7")->name, "HSLM-A7");
  EXPECT_FALSE(builtin_train("HSLM-A11"));
  EXPECT_FALSE(builtin_train("LM71"));
  EXPECT_EQ(builtin_train_names().size(), 10u);
  EXPECT_NEAR(hslm_a_train(9).axle_masses_kg().front(), 210e3 / 9.80665, 1e-9);
  const auto f = hslm_a_train(1).moving_forces();
  EXPECT_EQ(f.front().offset_m, 0.0);
  EXPECT_NEAR(f.back().offset_m, -397.525, 1e-9);  // behind the first axle
}

TEST(HslmA, EveryTrainIsWithinTheAnnexE400MetreLength) {
  // Annex E.1: HSLM covers trains up to 400 m; each universal train is one of them.
  for (const HslmA& row : hslm_a_table()) EXPECT_LE(hslm_a_train(row.number).length_m(), 400.0) << row.number;
}

TEST(HslmB, IsNForcesOf170kNAtSpacingD) {
  const Train b = hslm_b_train(15, 3.0);
  EXPECT_EQ(b.name, "HSLM-B");
  ASSERT_EQ(b.axles.size(), 15u);
  for (std::size_t i = 0; i < b.axles.size(); ++i) {
    EXPECT_NEAR(b.axles[i].behind_first_m, 3.0 * static_cast<double>(i), 1e-12);
    EXPECT_EQ(b.axles[i].force_N, 170e3);
  }
  EXPECT_NEAR(b.length_m(), 42.0, 1e-12);
  ASSERT_TRUE(b.regular_spacing_m);  // its resonance speeds are f1 d / i
  EXPECT_EQ(*b.regular_spacing_m, 3.0);
  EXPECT_EQ(*hslm_a_train(4).regular_spacing_m, 21.0);  // HSLM-A's are f1 D / i
  // Figure 6.13's ranges: N from 10 to 20, d from 2.5 m to 3.5 m.
  EXPECT_NO_THROW((void)hslm_b_train(10, 2.5));
  EXPECT_NO_THROW((void)hslm_b_train(20, 3.5));
  EXPECT_THROW((void)hslm_b_train(9, 3.0), std::invalid_argument);
  EXPECT_THROW((void)hslm_b_train(21, 3.0), std::invalid_argument);
  EXPECT_THROW((void)hslm_b_train(15, 2.4), std::invalid_argument);
  EXPECT_THROW((void)hslm_b_train(15, 3.6), std::invalid_argument);
  EXPECT_TRUE(is_hslm_b("hslm-b"));
  EXPECT_FALSE(builtin_train("HSLM-B"));  // it needs N and d
}

TEST(En1991Damping, Table66LowerBoundsAtSeveralSpans) {
  // Steel L = 10: 0.5 + 0.125 · 10 = 1.75 %; L = 25: 0.5 %.
  EXPECT_NEAR(en1991_2_damping_ratio(RailBridgeType::SteelComposite, 10.0), 0.0175, 1e-15);
  EXPECT_NEAR(en1991_2_damping_ratio(RailBridgeType::SteelComposite, 25.0), 0.0050, 1e-15);
  // Prestressed L = 5: 1.0 + 0.07 · 15 = 2.05 %; L = 20: 1.0 %.
  EXPECT_NEAR(en1991_2_damping_ratio(RailBridgeType::PrestressedConcrete, 5.0), 0.0205, 1e-15);
  EXPECT_NEAR(en1991_2_damping_ratio(RailBridgeType::PrestressedConcrete, 20.0), 0.0100, 1e-15);
  // Filler beam and reinforced concrete L = 15: 1.5 + 0.07 · 5 = 1.85 %; L = 40: 1.5 %.
  EXPECT_NEAR(en1991_2_damping_ratio(RailBridgeType::FillerBeamReinforced, 15.0), 0.0185, 1e-15);
  EXPECT_NEAR(en1991_2_damping_ratio(RailBridgeType::FillerBeamReinforced, 40.0), 0.0150, 1e-15);
  EXPECT_EQ(rail_bridge_type_from("composite"), RailBridgeType::SteelComposite);
  EXPECT_FALSE(rail_bridge_type_from("timber"));
}

TEST(En1991Damping, InteractionDampingFormulaAtSeveralSpans) {
  // L = 10: (0.187 − 0.064) / (1 − 0.441 − 0.44 + 0.255) = 0.123 / 0.374 %.
  EXPECT_NEAR(en1991_2_interaction_damping(10.0), 0.123 / 0.374 / 100, 1e-14);
  // L = 20: (0.374 − 0.256) / (1 − 0.882 − 1.76 + 2.04) = 0.118 / 0.398 %.
  EXPECT_NEAR(en1991_2_interaction_damping(20.0), 0.118 / 0.398 / 100, 1e-14);
  EXPECT_EQ(en1991_2_interaction_damping(30.0), 0.0);  // only for L < 30 m
  EXPECT_EQ(en1991_2_interaction_damping(45.0), 0.0);
}

// Across the 30 m edge the addition is continuous and never negative: the formula's numerator
// 0.0187 L − 0.00064 L² vanishes at 29.22 m, and between there and 30 m it would remove up to
// 0.006 % of damping. Swept every 1 cm from 25 to 31 m: Δζ ≥ 0, non-increasing from its zero
// on, and below 1e-6 (ratio) within 0.1 m of 30 m on either side, so no jump at the edge.
TEST(En1991Damping, InteractionDampingFallsToZeroWithoutAJumpOrANegativeValueAt30m) {
  double previous = en1991_2_interaction_damping(25.0);
  for (int cm = 2501; cm <= 3100; ++cm) {
    const double L = cm / 100.0, dz = en1991_2_interaction_damping(L);
    EXPECT_GE(dz, 0.0) << "L = " << L;
    EXPECT_LE(dz, previous + 1e-15) << "L = " << L;
    if (std::abs(L - 30.0) <= 0.1) {
      EXPECT_LT(dz, 1e-6) << "L = " << L;
    }
    previous = dz;
  }
  EXPECT_EQ(en1991_2_interaction_damping(29.5), 0.0);
}

TEST(En1991DynamicFactors, Phi2AndPhi3WithTheirBounds) {
  // LΦ = 10: √10 − 0.2 = 2.962278; Φ₂ = 1.44 / 2.962278 + 0.82, Φ₃ = 2.16 / 2.962278 + 0.73.
  EXPECT_NEAR(en1991_2_phi2(10.0), 1.44 / 2.9622777 + 0.82, 1e-7);
  EXPECT_NEAR(en1991_2_phi3(10.0), 2.16 / 2.9622777 + 0.73, 1e-7);
  EXPECT_EQ(en1991_2_phi2(1.0), 1.67);   // 1.44 / 0.8 + 0.82 = 2.62, capped
  EXPECT_EQ(en1991_2_phi3(1.0), 2.00);   // 2.16 / 0.8 + 0.73 = 3.43, capped
  EXPECT_EQ(en1991_2_phi2(100.0), 1.0);  // 1.44 / 9.8 + 0.82 = 0.967, floored
}

TEST(En1991DynamicFactors, AnnexCIrregularityAllowance) {
  // LΦ = 20 m, n₀ = 5 Hz, v = 50 m/s (α = 1): [56 e^{-4} + 50 (100/80 − 1) e^{-1}] / 100.
  EXPECT_NEAR(en1991_2_phi_irregularity(20.0, 5.0, 50.0), (56 * std::exp(-4.0) + 12.5 * std::exp(-1.0)) / 100, 1e-15);
  // v = 11 m/s: α = 1/2.
  EXPECT_NEAR(en1991_2_phi_irregularity(20.0, 5.0, 11.0), 0.5 * (56 * std::exp(-4.0) + 12.5 * std::exp(-1.0)) / 100,
              1e-15);
  EXPECT_EQ(en1991_2_phi_irregularity(30.0, 1.0, 50.0), 0.0);  // 56 e^-9 + 50 (0.375 − 1) e^-2.25 < 0: zero
}

TEST(En1990DeckAcceleration, CutoffIsTheLargestOf30Hz1point5F1AndF3) {
  EXPECT_EQ(en1990_deck_acceleration_cutoff_Hz(5.0, 45.0), 45.0);
  EXPECT_EQ(en1990_deck_acceleration_cutoff_Hz(4.0, 20.0), 30.0);
  EXPECT_EQ(en1990_deck_acceleration_cutoff_Hz(25.0, 30.0), 37.5);
  EXPECT_EQ(en1990_deck_acceleration_limit_m_per_s2(true), 3.5);
  EXPECT_EQ(en1990_deck_acceleration_limit_m_per_s2(false), 5.0);
}

}  // namespace
}  // namespace vbi

namespace vbi {
namespace {

// LM71 at mid-span of a simply supported beam (L = 20 m, EI = 1): the influence line of the
// mid-span deflection is η(s) = −s (3L² − 4s²) / (48 EI) for s ≤ L/2 (symmetric). The extreme
// puts the group at mid-span: 250 kN · 2 [η(L/2 − 0.8) + η(L/2 − 2.4)], and 80 kN/m beyond
// 3.2 m from it: −2 · 80 kN/m · (3L²a²/2 − a⁴) / (48 EI), a = L/2 − 3.2. Tolerance: the
// trapezoidal rule on 1 cm samples, 1e-6 relative.
TEST(Lm71, MidspanDeflectionOfASimplySupportedBeamMatchesTheClosedForm) {
  const double L = 20.0, step = 0.01;
  auto eta = [&](double s) {
    const double u = s <= L / 2 ? s : L - s;
    return -u * (3 * L * L - 4 * u * u) / 48.0;
  };
  std::vector<double> line;
  for (int i = 0; i <= 2000; ++i) line.push_back(eta(i * step));
  const double a = L / 2 - 3.2;
  const double expected = 250e3 * 2 * (eta(L / 2 - 0.8) + eta(L / 2 - 2.4)) -
                          2 * 80e3 * (1.5 * L * L * a * a - a * a * a * a) / 48.0;
  EXPECT_NEAR(lm71_extreme(line, step) / expected, 1.0, 1e-6);
  EXPECT_NEAR(lm71_extreme(line, step, 1.33) / expected, 1.33, 1.33e-6);  // α scales it
}

// On a line of both signs (a two-span beam's support region), the distributed load covers only
// the parts of the sign sought: adding a positive lobe far from the group changes nothing.
TEST(Lm71, DistributedLoadOnlyWhereUnfavourable) {
  const double step = 0.05;
  std::vector<double> base, lobe;
  for (int i = 0; i <= 800; ++i) {  // 40 m
    const double s = i * step;
    const double down = s < 20 ? -std::sin(3.14159265358979 * s / 20) : 0.0;
    base.push_back(down);
    lobe.push_back(s < 20 ? down : 0.3 * std::sin(3.14159265358979 * (s - 20) / 20));
  }
  EXPECT_NEAR(lm71_extreme(base, step), lm71_extreme(lobe, step), 1e-9 * std::abs(lm71_extreme(base, step)));
  EXPECT_LT(lm71_extreme(base, step), 0.0);  // the sag dominates
}

// LM71 on the mid-span moment of a simply supported 20 m span (line s/2, then (L − s)/2),
// worked by hand: with the group's centre 0.8 m past mid-span an axle sits on the kink; the
// axles give 250 (4.2 + 5 + 4.2 + 3.4) = 4200 kN m, which stays so for a centre within
// ±0.8 m, and the 80 kN/m beyond 3.2 m of the centre ∫₀^7.6 s/2 + ∫₀^6 u/2 = 14.44 + 9 m²
// gives 1875.2 kN m (centred: 2 · 11.56 → 1849.6; the offset wins): 6075.2 kN m. Through
// vbi's influence line of the FE beam, sampled every 1/16 element as vbi rail samples it.
TEST(Lm71, MidspanMomentOfASimplySupportedSpanIsTheHandValue) {
  BeamDescription d;
  d.spans = {{20.0, {8e10, 2.8e11, 25000.0}}};
  d.elements_per_span = 10;
  d.supports = {{SupportKind::Pinned, {}}, {SupportKind::Roller, {}}};
  const BeamModel beam = BeamModel::build(d);
  const double step = 2.0 / 16;
  std::vector<double> s;
  for (int i = 0; i <= 160; ++i) s.push_back(i * step);
  const auto eta = bending_moment_influence_line(beam, 10.0, s);
  EXPECT_NEAR(lm71_extreme(eta, step), 6075.2e3, 1e-9 * 6075.2e3);
}

// A train standing on a line: one axle P on the mid-span moment line gives P L / 4; two
// 250 kN axles 1.6 m apart, one on the kink, 250 (5 + 4.2) = 2300 kN m; on a line of one
// sign (a support's hogging) the extreme keeps its sign.
TEST(StaticTrain, AxlesOnTheSimplySupportedMomentLine) {
  const double L = 20.0, step = 0.05;
  std::vector<double> eta, hog;
  for (int i = 0; i <= 400; ++i) {
    const double x = i * step;
    eta.push_back(x <= L / 2 ? x / 2 : (L - x) / 2);
    hog.push_back(-eta.back());
  }
  Train one;
  one.axles = {{0.0, 100e3}};
  EXPECT_NEAR(static_train_extreme(eta, step, one), 100e3 * L / 4, 1e-9 * 100e3 * L);
  Train two;
  two.axles = {{0.0, 250e3}, {1.6, 250e3}};
  EXPECT_NEAR(static_train_extreme(eta, step, two), 2300e3, 1e-9 * 2300e3);
  EXPECT_NEAR(static_train_extreme(hog, step, two), -2300e3, 1e-9 * 2300e3);
}

}  // namespace
}  // namespace vbi
