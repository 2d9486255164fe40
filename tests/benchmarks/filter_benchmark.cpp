// One full filter step (kinematics + rows + ATACOM + saturation + guard) on the paper's two
// problems, and the dense form (constraints/README.md#one-filter-step) on the same rows in the same run (ratio = fast / dense).
// Run: bash tools/bench.sh  (median and max over 20 repetitions)
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>

#include "../common/dense_atacom.hpp"
#include "../common/scenarios.hpp"
#include "tangent/constraints/filter_config.hpp"
#include "../common/seeded_random.hpp"

namespace {

using namespace tangent::testing;

struct Problem {
  Robot robot;
  std::unique_ptr<AtacomFilter> filter;
  std::vector<Eigen::VectorXd> qs, actions;
};

Problem& problem(const std::string& name) {
  static std::map<std::string, Problem> cache;
  if (auto it = cache.find(name); it != cache.end()) return it->second;
  const bool pick = name == "pick_fr3";
  Problem p{loadBundled(pick ? "fr3" : "iiwa14"), nullptr, {}, {}};
  const auto file = readFilterFile(std::string(TANGENT_SOURCE_DIR) + "/data/filters/" +
                                   (pick ? "pick_fr3.yaml" : "air_hockey_iiwa14.yaml")).value();
  std::mt19937 rng(1);
  ConstraintSet scene;
  RowSetOptions rows = file.rows;
  if (pick) {
    scene = tableWithBoxes(rng, 4);
    if (rows.scene_links.empty()) rows.scene_links = *p.robot.config.scene_links;  // the file's own first, as setupFilter
  }
  auto set = RowSet::build(p.robot.model, p.robot.cover, scene, rows).value();
  for (int i = 0; i < 64; ++i) {
    Eigen::VectorXd q;
    randomSafeStart(set, p.robot.model, rng, 0.0, &q);
    p.qs.push_back(q);
    p.actions.push_back(tangent::testing::uniformVector(rng, p.robot.model.dof()));
  }
  p.filter = std::make_unique<AtacomFilter>(AtacomFilter::create(set, makeConfig(file, p.robot.model)).value());
  return cache.emplace(name, std::move(p)).first->second;
}

void BM_FilterStep(benchmark::State& state, const std::string& name) {
  Problem& p = problem(name);
  Eigen::VectorXd dq(p.filter->dof());
  std::size_t i = 0;
  for (auto _ : state) {
    p.filter->step(p.qs[i % p.qs.size()], p.actions[i % p.actions.size()], dq);
    ++i;
    benchmark::DoNotOptimize(dq.data());
  }
  state.counters["rows"] = p.filter->rows();
}

void BM_DenseForm(benchmark::State& state, const std::string& name) {
  Problem& p = problem(name);
  RowSet rows = p.filter->rowSet();
  const auto& c = p.filter->config();
  const int n = rows.dof(), m = rows.rows();
  Eigen::VectorXd k(m), psi(m), beta = Eigen::VectorXd::Constant(m, c.beta_scene);
  Eigen::MatrixXd J(m, n);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& q = p.qs[i % p.qs.size()];
    rows.evaluate(q, k, J, psi);
    const Dense d = denseAtacom(k, J, psi, c.v_max, beta, p.actions[i % p.actions.size()].cwiseQuotient(c.v_max), c.atacom);
    benchmark::DoNotOptimize(d.u_aux.data());
    ++i;
  }
  state.counters["rows"] = m;
}

double maxOf(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

}  // namespace

BENCHMARK_CAPTURE(BM_FilterStep, airhockey_iiwa14, std::string("airhockey_iiwa14"))->ComputeStatistics("max", maxOf);
BENCHMARK_CAPTURE(BM_DenseForm, airhockey_iiwa14, std::string("airhockey_iiwa14"))->ComputeStatistics("max", maxOf);
BENCHMARK_CAPTURE(BM_FilterStep, pick_fr3, std::string("pick_fr3"))->ComputeStatistics("max", maxOf);
// ~2 s per dense step at 819 rows (an SVD of an 819 x 826 matrix): a few iterations suffice
BENCHMARK_CAPTURE(BM_DenseForm, pick_fr3, std::string("pick_fr3"))->ComputeStatistics("max", maxOf)->Iterations(5);

BENCHMARK_MAIN();
