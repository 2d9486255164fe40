// fitBox against a brute-force oracle (dense SO(3) sampling + local refinement), the PCA box,
// and the box invariants: containment, a proper rotation, thickness, margin, stable axes.
#include "tangent/perception/oriented_box.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "../common/seeded_random.hpp"

namespace tangent::perception {
namespace {

using Eigen::Matrix3d;
using Eigen::Matrix3Xd;
using Eigen::Vector3d;

// ---------------------------------------------------------------------------------------------
// the oracle: simple on purpose, shares no code with the fitter

// thickness-clamped volume of the box with axes R (columns) around all points
double clampedVolume(const Matrix3d& R, const Matrix3Xd& points, double t) {
  Vector3d lo = Vector3d::Constant(1e300), hi = Vector3d::Constant(-1e300);
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    const Vector3d q = R.transpose() * points.col(i);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Vector3d ext = hi - lo;
  return std::max(ext.x(), t) * std::max(ext.y(), t) * std::max(ext.z(), t);
}

Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

// 2000 uniformly random rotations; the best 6 are refined by random-axis descent with a step that
// shrinks from 0.1 rad to 1e-6 rad.
double oracleVolume(const Matrix3Xd& points, double t, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::pair<double, Matrix3d>> samples;
  for (int i = 0; i < 2000; ++i) {
    const Matrix3d R = randomRotation(rng);
    samples.emplace_back(clampedVolume(R, points, t), R);
  }
  std::partial_sort(samples.begin(), samples.begin() + 6, samples.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
  std::normal_distribution<double> g(0.0, 1.0);
  double best = samples.front().first;
  for (int s = 0; s < 6; ++s) {
    auto [value, R] = samples[static_cast<std::size_t>(s)];
    for (double step = 0.1; step > 1e-6; step *= 0.5) {
      for (int tries = 0; tries < 30; ++tries) {
        const Vector3d axis = Vector3d(g(rng), g(rng), g(rng)).normalized();
        const Matrix3d cand = R * Eigen::AngleAxisd(step, axis).toRotationMatrix();
        const double v = clampedVolume(cand, points, t);
        if (v < value) value = v, R = cand, tries = 0;
      }
    }
    best = std::min(best, value);
  }
  return best;
}

// ---------------------------------------------------------------------------------------------
// point sets

std::uniform_real_distribution<double> unit(-1.0, 1.0);

// n points on the surface of a box with half sizes `half` (optionally only the faces a camera
// above sees), rotated, translated, with Gaussian noise
Matrix3Xd boxSurface(std::mt19937& rng, int n, const Vector3d& half, double noise, bool partial = false) {
  std::normal_distribution<double> g(0.0, noise > 0 ? noise : 1.0);
  const Matrix3d R = randomRotation(rng);
  const Vector3d offset(unit(rng), unit(rng), unit(rng));
  Matrix3Xd P(3, n);
  for (int i = 0; i < n; ++i) {
    Vector3d p(half.x() * unit(rng), half.y() * unit(rng), half.z() * unit(rng));
    const int face = static_cast<int>(rng() % 3);
    p(face) = (partial || rng() % 2 ? 1.0 : -1.0) * half(face);
    if (noise > 0) p += Vector3d(g(rng), g(rng), g(rng));
    P.col(i) = R * p + offset;
  }
  return P;
}

Matrix3Xd boxVolume(std::mt19937& rng, int n, const Vector3d& half) {
  const Matrix3d R = randomRotation(rng);
  Matrix3Xd P(3, n);
  for (int i = 0; i < n; ++i) P.col(i) = R * Vector3d(half.x() * unit(rng), half.y() * unit(rng), half.z() * unit(rng));
  return P;
}

Matrix3Xd cylinder(std::mt19937& rng, int n, double radius, double half_height) {
  const Matrix3d R = randomRotation(rng);
  Matrix3Xd P(3, n);
  for (int i = 0; i < n; ++i) {
    const double a = 3.14159265358979 * unit(rng);
    P.col(i) = R * Vector3d(radius * std::cos(a), radius * std::sin(a), half_height * unit(rng));
  }
  return P;
}

Matrix3Xd gaussianBlob(std::mt19937& rng, int n, const Vector3d& sigma) {
  std::normal_distribution<double> g(0.0, 1.0);
  const Matrix3d R = randomRotation(rng);
  Matrix3Xd P(3, n);
  for (int i = 0; i < n; ++i) P.col(i) = R * Vector3d(sigma.x() * g(rng), sigma.y() * g(rng), sigma.z() * g(rng));
  return P;
}

Matrix3Xd randomPoints(std::mt19937& rng, int n) {
  Matrix3Xd P(3, n);
  for (int i = 0; i < n; ++i) P.col(i) = 0.1 * Vector3d(unit(rng), unit(rng), unit(rng));
  return P;
}

// points in a rotated plane (a flat sheet or a polygon), optionally with noise
Matrix3Xd planar(std::mt19937& rng, int n, double noise) {
  std::normal_distribution<double> g(0.0, noise > 0 ? noise : 1.0);
  const Matrix3d R = randomRotation(rng);
  Matrix3Xd P(3, n);
  for (int i = 0; i < n; ++i) {
    const double a = 3.14159265358979 * unit(rng);
    const double r = 0.1 * std::sqrt(0.5 * (1 + unit(rng)));
    P.col(i) = R * Vector3d(r * std::cos(a) * 1.5, r * std::sin(a), noise > 0 ? g(rng) : 0.0);
  }
  return P;
}

Matrix3Xd collinear(std::mt19937& rng, int n) {
  const Vector3d dir = randomRotation(rng).col(0), origin(unit(rng), unit(rng), unit(rng));
  Matrix3Xd P(3, n);
  for (int i = 0; i < n; ++i) P.col(i) = origin + 0.2 * unit(rng) * dir;
  return P;
}

Matrix3Xd duplicates(std::mt19937& rng, int distinct, int copies) {
  const Matrix3Xd base = randomPoints(rng, distinct);
  Matrix3Xd P(3, distinct * copies);
  for (int i = 0; i < P.cols(); ++i) P.col(i) = base.col(i % distinct);
  return P;
}

// sanitizer builds run every other set of each family (same seeds, same assertions)
#if defined(__SANITIZE_ADDRESS__)
constexpr int kSetStride = 2;
#else
constexpr int kSetStride = 1;
#endif

struct Family {
  std::string name;
  int count;
  std::function<Matrix3Xd(std::mt19937&)> make;
  double min_thickness_m = 0.0;
};

std::vector<Family> families() {
  return {
      {"cube_volume", 6, [](std::mt19937& r) { return boxVolume(r, 300, Vector3d(0.05, 0.05, 0.05)); }},
      {"cube_surface_noisy", 6, [](std::mt19937& r) { return boxSurface(r, 400, Vector3d(0.05, 0.05, 0.05), 0.001); }},
      {"box_surface", 6, [](std::mt19937& r) { return boxSurface(r, 400, Vector3d(0.1, 0.06, 0.03), 0.0); }},
      {"box_partial_view", 6, [](std::mt19937& r) { return boxSurface(r, 400, Vector3d(0.1, 0.05, 0.04), 0.001, true); }},
      {"slab", 6, [](std::mt19937& r) { return boxSurface(r, 400, Vector3d(0.15, 0.1, 0.005), 0.0005); }},
      {"needle", 6, [](std::mt19937& r) { return boxSurface(r, 300, Vector3d(0.2, 0.005, 0.004), 0.0003); }},
      {"random_aspect", 8,
       [](std::mt19937& r) {
         const Vector3d half = Vector3d(0.01, 0.01, 0.01) + 0.1 * Vector3d(1 + unit(r), 1 + unit(r), 1 + unit(r));
         return boxSurface(r, 300, half, 0.001);
       }},
      {"cylinder", 5, [](std::mt19937& r) { return cylinder(r, 400, 0.04, 0.08); }},
      {"gaussian_blob", 5, [](std::mt19937& r) { return gaussianBlob(r, 300, Vector3d(0.05, 0.03, 0.01)); }},
      {"random_few", 8, [](std::mt19937& r) { return randomPoints(r, 5 + static_cast<int>(r() % 20)); }},
      {"random_cloud", 5, [](std::mt19937& r) { return randomPoints(r, 200); }},
      {"planar", 4, [](std::mt19937& r) { return planar(r, 200, 0.0); }, 0.005},
      {"planar_noisy", 4, [](std::mt19937& r) { return planar(r, 200, 1e-4); }, 0.005},
      {"collinear", 3, [](std::mt19937& r) { return collinear(r, 50); }, 0.005},
      {"duplicates", 3, [](std::mt19937& r) { return duplicates(r, 6, 5); }, 0.001},
      {"single_point", 2, [](std::mt19937& r) { return randomPoints(r, 1); }, 0.005},
  };
}

void expectProperBox(const OrientedBox& box, const Matrix3Xd& P, double t, const std::string& what) {
  const Matrix3d& R = box.R_base_box;
  EXPECT_LT((R.transpose() * R - Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12) << what;
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12) << what;
  EXPECT_TRUE(box.center_base.allFinite() && box.size_m.allFinite()) << what;
  EXPECT_GE(box.size_m.minCoeff(), t * (1 - 1e-12)) << what;
  int outside = 0;
  for (Eigen::Index i = 0; i < P.cols(); ++i) outside += !box.contains(P.col(i));
  EXPECT_EQ(outside, 0) << what;
}

OrientedBox fit(const Matrix3Xd& P, BoxFitOptions options = {}) {
  auto result = fitBox(P, options);
  EXPECT_TRUE(result.ok()) << result.message();
  return result.ok() ? result.value() : OrientedBox{};
}

// ---------------------------------------------------------------------------------------------

TEST(OrientedBox, MinVolumeMatchesBruteForceOracle) {
  std::mt19937 rng(20261212);
  double sum = 0.0, worst = 0.0;
  int count = 0;
  std::printf("%-20s %5s %9s %9s %9s\n", "family", "sets", "mean", "worst", "vs_pca");
  for (const auto& family : families()) {
    double fsum = 0.0, fworst = 0.0, fpca = 0.0;
    int sets = 0;
    for (int k = 0; k < family.count; ++k) {
      const Matrix3Xd P = family.make(rng);
      if (k % kSetStride != 0) continue;
      ++sets;
      BoxFitOptions options;
      options.min_thickness_m = family.min_thickness_m;
      const OrientedBox box = fit(P, options);
      expectProperBox(box, P, family.min_thickness_m, family.name + " #" + std::to_string(k));
      const double oracle = oracleVolume(P, family.min_thickness_m, static_cast<std::uint32_t>(rng()));
      const double ratio = box.volume() / oracle;
      // PCA baseline with the same thickness rule
      const OrientedBox pca = pcaBox(P);
      const double pca_volume = clampedVolume(pca.R_base_box, P, family.min_thickness_m);
      EXPECT_LE(box.volume(), pca_volume * (1 + 1e-9)) << family.name << " #" << k;
      fsum += ratio;
      fworst = std::max(fworst, ratio);
      fpca += box.volume() / pca_volume;
      EXPECT_LE(ratio, 1.10) << family.name << " #" << k;
    }
    std::printf("%-20s %5d %9.4f %9.4f %9.4f\n", family.name.c_str(), sets, fsum / sets, fworst, fpca / sets);
    sum += fsum;
    count += sets;
    worst = std::max(worst, fworst);
  }
  std::printf("%-20s %5d %9.4f %9.4f\n", "all", count, sum / count, worst);
  EXPECT_LE(sum / count, 1.02);
  EXPECT_LE(worst, 1.10);
}

// an exact box (its 8 corners plus interior points): the fit recovers its size and pose
TEST(OrientedBox, RecoversAnExactBox) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    const Matrix3d R = randomRotation(rng);
    const Vector3d size(0.3, 0.12, 0.05), center(unit(rng), unit(rng), unit(rng));
    Matrix3Xd P(3, 208);
    for (int k = 0; k < 8; ++k)
      P.col(k) = center + R * Vector3d((k & 1) ? 0.15 : -0.15, (k & 2) ? 0.06 : -0.06, (k & 4) ? 0.025 : -0.025);
    for (int i = 8; i < P.cols(); ++i) P.col(i) = center + R * (0.5 * size).cwiseProduct(Vector3d(unit(rng), unit(rng), unit(rng)));
    BoxFitOptions options;
    options.min_thickness_m = 0.0;
    const OrientedBox box = fit(P, options);
    Vector3d sorted = box.size_m;
    std::sort(sorted.data(), sorted.data() + 3);
    EXPECT_NEAR(sorted(0), 0.05, 1e-9);
    EXPECT_NEAR(sorted(1), 0.12, 1e-9);
    EXPECT_NEAR(sorted(2), 0.3, 1e-9);
    EXPECT_LT((box.center_base - center).norm(), 1e-9);
    // every box axis is (±) one of the true axes
    const Matrix3d M = (R.transpose() * box.R_base_box).cwiseAbs();
    EXPECT_NEAR(M.colwise().maxCoeff().minCoeff(), 1.0, 1e-9);
    expectProperBox(box, P, 0.0, "exact box");
  }
}

// Every point of a sampled ellipsoid is a hull vertex (a smooth convex surface without noise):
// past 4096 of them the search is steered by an even subsample of the vertices, and the box is
// still measured over every point. The minimum box of an ellipsoid is the one along its axes,
// volume 8abc (the affine image of the cube around a ball).
TEST(OrientedBox, ManyHullVerticesStillGiveTheMinimumBox) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  const Matrix3d R = randomRotation(rng);
  const Vector3d half(0.3, 0.2, 0.1), center(0.4, -0.2, 0.6);
  Matrix3Xd P(3, 20000);
  for (Eigen::Index i = 0; i < P.cols(); ++i)
    P.col(i) = center + R * Vector3d(g(rng), g(rng), g(rng)).normalized().cwiseProduct(half);
  const OrientedBox box = fit(P);
  expectProperBox(box, P, BoxFitOptions{}.min_thickness_m, "ellipsoid");
  EXPECT_LE(box.volume(), 8 * half.prod() * 1.005);
  for (int a = 0; a < 3; ++a)  // along the ellipsoid's axes
    EXPECT_GT((box.R_base_box.transpose() * R.col(a)).cwiseAbs().maxCoeff(), std::cos(2.0 * M_PI / 180)) << a;
}

TEST(OrientedBox, NeverLargerThanPcaBox) {
  std::mt19937 rng(11);
  BoxFitOptions options;
  options.min_thickness_m = 0.0;
  for (int trial = 0; trial < 30; ++trial) {
    const Matrix3Xd P = trial % 3 == 0 ? gaussianBlob(rng, 500, Vector3d(0.05, 0.04, 0.03))
                        : trial % 3 == 1 ? boxSurface(rng, 500, Vector3d(0.1, 0.1, 0.02), 0.002)
                                         : randomPoints(rng, 4 + trial);
    EXPECT_LE(fit(P, options).volume(), pcaBox(P).volume() * (1 + 1e-9)) << trial;
  }
}

TEST(OrientedBox, PcaMethodIsThePcaBox) {
  std::mt19937 rng(12);
  const Matrix3Xd P = gaussianBlob(rng, 400, Vector3d(0.05, 0.02, 0.01));
  BoxFitOptions options;
  options.method = BoxMethod::kPca;
  options.min_thickness_m = 0.0;
  const OrientedBox a = fit(P, options), b = pcaBox(P);
  EXPECT_LT((a.R_base_box - b.R_base_box).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.size_m - b.size_m).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.center_base - b.center_base).norm(), 1e-12);
  expectProperBox(a, P, 0.0, "pca");
}

TEST(OrientedBox, DegenerateInputs) {
  std::mt19937 rng(13);
  const double t = 0.005;
  BoxFitOptions options;
  options.min_thickness_m = t;
  std::map<std::string, Matrix3Xd> sets = {
      {"planar", planar(rng, 100, 0.0)},
      {"collinear", collinear(rng, 40)},
      {"duplicates", duplicates(rng, 4, 10)},
      {"all_same", duplicates(rng, 1, 20)},
      {"single", randomPoints(rng, 1)},
      {"two", randomPoints(rng, 2)},
      {"three", randomPoints(rng, 3)},
      {"four_coplanar", planar(rng, 4, 0.0)},
  };
  for (const auto& [name, P] : sets) {
    const OrientedBox box = fit(P, options);
    expectProperBox(box, P, t, name);
  }
  // a single point: a cube of the minimum thickness centred on it
  const OrientedBox point = fit(sets["single"], options);
  EXPECT_LT((point.center_base - sets["single"].col(0)).norm(), 1e-12);
  EXPECT_LT((point.size_m - Vector3d::Constant(t)).cwiseAbs().maxCoeff(), 1e-15);
  // a segment: its length on one axis, the thickness on the others
  const OrientedBox line = fit(sets["two"], options);
  Vector3d sorted = line.size_m;
  std::sort(sorted.data(), sorted.data() + 3);
  EXPECT_NEAR(sorted(2), (sets["two"].col(0) - sets["two"].col(1)).norm(), 1e-12);
  EXPECT_NEAR(sorted(1), t, 1e-15);
  // a planar set: the thickness along the normal, the in-plane rectangle as in the oracle
  const Matrix3Xd& flat = sets["planar"];
  const OrientedBox sheet = fit(flat, options);
  EXPECT_NEAR(sheet.size_m.minCoeff(), t, 1e-12);
  EXPECT_LE(sheet.volume(), oracleVolume(flat, t, 5) * 1.001);
}

TEST(OrientedBox, MinThicknessHonoured) {
  std::mt19937 rng(14);
  const Matrix3Xd sheet = boxSurface(rng, 300, Vector3d(0.1, 0.08, 0.0005), 0.0);  // 1 mm thick
  for (double t : {0.0, 0.002, 0.01, 0.05}) {
    BoxFitOptions options;
    options.min_thickness_m = t;
    const OrientedBox box = fit(sheet, options);
    expectProperBox(box, sheet, t, "t=" + std::to_string(t));
    EXPECT_NEAR(box.size_m.minCoeff(), std::max(t, 0.001), 1e-6) << t;
  }
}

TEST(OrientedBox, MarginAddsTwiceTheMarginToEverySize) {
  std::mt19937 rng(15);
  const Matrix3Xd P = boxSurface(rng, 500, Vector3d(0.1, 0.05, 0.02), 0.001);
  for (auto method : {BoxMethod::kMinVolume, BoxMethod::kGravityAligned, BoxMethod::kPca}) {
    BoxFitOptions options;
    options.method = method;
    const OrientedBox plain = fit(P, options);
    options.margin_m = 0.013;
    const OrientedBox inflated = fit(P, options);
    EXPECT_LT((inflated.size_m - plain.size_m - Vector3d::Constant(0.026)).cwiseAbs().maxCoeff(), 1e-12)
        << toString(method);
    EXPECT_LT((inflated.R_base_box - plain.R_base_box).cwiseAbs().maxCoeff(), 1e-12) << toString(method);
    EXPECT_LT((inflated.center_base - plain.center_base).norm(), 1e-12) << toString(method);
  }
}

TEST(OrientedBox, CanonicalizationIsVolumePreservingAndIdempotent) {
  std::mt19937 rng(16);
  for (int trial = 0; trial < 50; ++trial) {
    OrientedBox box;
    box.R_base_box = randomRotation(rng);
    box.size_m = Vector3d(0.1 + 0.1 * unit(rng), 0.2, 0.05);
    box.center_base = Vector3d(unit(rng), unit(rng), unit(rng));
    const auto corners_before = box.corners();
    const Matrix3d R_ref = trial % 2 ? Matrix3d::Identity() : randomRotation(rng);
    OrientedBox once = box;
    canonicalizeAxes(&once, R_ref);
    EXPECT_NEAR(once.volume(), box.volume(), 1e-15);
    EXPECT_NEAR(once.R_base_box.determinant(), 1.0, 1e-12);
    // the same solid: every old corner is a new corner
    const auto corners_after = once.corners();
    for (const auto& c : corners_before) {
      double nearest = 1e9;
      for (const auto& d : corners_after) nearest = std::min(nearest, (c - d).norm());
      EXPECT_LT(nearest, 1e-12);
    }
    // it is the closest of the 24 labellings
    EXPECT_GE((R_ref.transpose() * once.R_base_box).trace(), (R_ref.transpose() * box.R_base_box).trace() - 1e-12);
    OrientedBox twice = once;
    canonicalizeAxes(&twice, R_ref);
    EXPECT_EQ(twice.R_base_box, once.R_base_box);
    EXPECT_EQ(twice.size_m, once.size_m);
  }
}

// a slowly turning object keeps its axis labels when the previous rotation is the reference
TEST(OrientedBox, CanonicalizationFollowsThePreviousFrame) {
  std::mt19937 rng(17);
  const Matrix3Xd body = boxSurface(rng, 400, Vector3d(0.08, 0.079, 0.03), 0.0);  // nearly square
  Matrix3d previous = fit(body).R_base_box;
  Vector3d previous_size = fit(body).size_m;
  for (int step = 1; step <= 60; ++step) {
    const Matrix3d turn = Eigen::AngleAxisd(step * 0.03, Vector3d::UnitZ()).toRotationMatrix();
    BoxFitOptions options;
    options.R_reference_base = previous;
    const OrientedBox box = fit(turn * body, options);
    // columns move by at most the turn increment (plus fit noise): no swaps, no sign flips
    EXPECT_LT((box.R_base_box - previous).cwiseAbs().maxCoeff(), 0.1) << step;
    EXPECT_LT((box.size_m - previous_size).cwiseAbs().maxCoeff(), 1e-6) << step;
    previous = box.R_base_box;
    previous_size = box.size_m;
  }
}

TEST(OrientedBox, ShuffledInputGivesTheSameBox) {
  std::mt19937 rng(18);
  for (int trial = 0; trial < 8; ++trial) {
    const Matrix3Xd P = trial % 2 ? boxSurface(rng, 600, Vector3d(0.1, 0.06, 0.03), 0.001)
                                  : cylinder(rng, 500, 0.03, 0.1);
    std::vector<int> order(static_cast<std::size_t>(P.cols()));
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    Matrix3Xd Q(3, P.cols());
    for (std::size_t i = 0; i < order.size(); ++i) Q.col(static_cast<Eigen::Index>(i)) = P.col(order[i]);
    const OrientedBox a = fit(P), b = fit(Q);
    EXPECT_NEAR(a.volume() / b.volume(), 1.0, 1e-4) << trial;
    EXPECT_LT((a.R_base_box - b.R_base_box).cwiseAbs().maxCoeff(), 1e-2) << trial;
    EXPECT_LT((a.size_m - b.size_m).cwiseAbs().maxCoeff(), 1e-4) << trial;
    EXPECT_LT((a.center_base - b.center_base).norm(), 1e-4) << trial;
  }
}

TEST(OrientedBox, RotatedInputGivesTheRotatedBox) {
  std::mt19937 rng(19);
  for (int trial = 0; trial < 8; ++trial) {
    const Matrix3Xd P = boxSurface(rng, 500, Vector3d(0.1, 0.05, 0.03), 0.001);
    const Matrix3d R = randomRotation(rng);
    const Vector3d shift(unit(rng), unit(rng), unit(rng));
    const Matrix3Xd Q = (R * P).colwise() + shift;
    const OrientedBox a = fit(P), b = fit(Q);
    EXPECT_NEAR(b.volume() / a.volume(), 1.0, 1e-4) << trial;
    // the same solid moved: the moved corners of a are the corners of b
    for (const auto& c : a.corners()) {
      double nearest = 1e9;
      for (const auto& d : b.corners()) nearest = std::min(nearest, (R * c + shift - d).norm());
      EXPECT_LT(nearest, 2e-3) << trial;
    }
  }
}

TEST(OrientedBox, GravityAlignedRotatesOnlyAboutUp) {
  std::mt19937 rng(20);
  for (const Vector3d& up_raw : {Vector3d(0, 0, 1), Vector3d(0.2, -0.1, 2.0), Vector3d(1, 1, 0)}) {
    const Vector3d up = up_raw.normalized();
    const Matrix3Xd P = boxSurface(rng, 500, Vector3d(0.1, 0.05, 0.03), 0.001);
    BoxFitOptions options;
    options.method = BoxMethod::kGravityAligned;
    options.up_base = up_raw;
    const OrientedBox box = fit(P, options);
    expectProperBox(box, P, options.min_thickness_m, "gravity");
    const Vector3d alignment = (box.R_base_box.transpose() * up).cwiseAbs();
    EXPECT_NEAR(alignment.maxCoeff(), 1.0, 1e-12);
    // oracle: dense angle sampling about up, with the same thickness rule
    const Vector3d u = up.unitOrthogonal(), v = up.cross(u);
    auto volumeAt = [&](double a) {
      Matrix3d R;
      R << std::cos(a) * u + std::sin(a) * v, -std::sin(a) * u + std::cos(a) * v, up;
      return clampedVolume(R, P, options.min_thickness_m);
    };
    // 2000 angles over the quarter turn, then 2000 around the best of them
    const double coarse = 3.14159265358979 * 0.5 / 2000;
    double best = 1e9, best_angle = 0.0;
    for (int i = 0; i < 2000; ++i)
      if (const double vol = volumeAt(i * coarse); vol < best) best = vol, best_angle = i * coarse;
    for (int i = -1000; i <= 1000; ++i) best = std::min(best, volumeAt(best_angle + i * coarse / 1000));
    EXPECT_LE(box.volume(), best * (1 + 1e-6));
    EXPECT_GE(box.volume(), best * (1 - 1e-3));
  }
}

TEST(OrientedBox, CornersAndContains) {
  OrientedBox box;
  box.center_base = Vector3d(1, 2, 3);
  box.R_base_box = Eigen::AngleAxisd(0.3, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  box.size_m = Vector3d(0.2, 0.4, 0.6);
  EXPECT_NEAR(box.volume(), 0.048, 1e-15);
  const auto c = box.corners();
  for (const auto& p : c) EXPECT_TRUE(box.contains(p));
  EXPECT_NEAR((c[7] - c[0]).norm(), box.size_m.norm(), 1e-12);
  EXPECT_FALSE(box.contains(box.center_base + box.R_base_box * Vector3d(0.101, 0, 0)));
  EXPECT_TRUE(box.contains(box.center_base + box.R_base_box * Vector3d(0.101, 0, 0), 0.002));
}

TEST(OrientedBox, RejectsBadInput) {
  std::mt19937 rng(11);
  Matrix3Xd P = tangent::testing::uniformMatrix(rng, 3, 20);
  EXPECT_FALSE(fitBox(Matrix3Xd(3, 0)).ok());
  P(1, 7) = std::numeric_limits<double>::quiet_NaN();
  P(2, 9) = std::numeric_limits<double>::infinity();
  const auto bad = fitBox(P);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.errors().front().key, "points_base[7]");
  EXPECT_NE(bad.message().find("2 non-finite"), std::string::npos) << bad.message();
  EXPECT_EQ(pcaBox(P).volume(), 0.0);

  const Matrix3Xd good = tangent::testing::uniformMatrix(rng, 3, 20);
  auto expectOptionError = [&](BoxFitOptions options, const std::string& key) {
    const auto result = fitBox(good, options);
    ASSERT_FALSE(result.ok()) << key;
    EXPECT_EQ(result.errors().front().key, key);
  };
  BoxFitOptions o;
  o.min_thickness_m = std::numeric_limits<double>::quiet_NaN();
  expectOptionError(o, "options.min_thickness_m");
  o = {};
  o.min_thickness_m = -1;
  expectOptionError(o, "options.min_thickness_m");
  o = {};
  o.margin_m = std::numeric_limits<double>::infinity();
  expectOptionError(o, "options.margin_m");
  o = {};
  o.up_base = Vector3d::Zero();
  expectOptionError(o, "options.up_base");
  o = {};
  o.up_base(0) = std::numeric_limits<double>::quiet_NaN();
  expectOptionError(o, "options.up_base");
  o = {};
  o.R_reference_base = -Matrix3d::Identity();
  expectOptionError(o, "options.R_reference_base");
}

}  // namespace
}  // namespace tangent::perception
