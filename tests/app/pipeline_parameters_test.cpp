// The parameter table: every entry round-trips through set/get and lands in the field it names
// (checked against the PipelineConfig member directly, not through the table); bad keys, values and
// ranges are errors naming the key.
#include "pipeline_parameters.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

namespace {

using irbl::app::get_pipeline_parameter;
using irbl::app::ParameterType;
using irbl::app::pipeline_parameters;
using irbl::app::set_pipeline_parameter;
using irbl::pipeline::PipelineConfig;

TEST(PipelineParameters, NamesAreUniqueAndDefaultsInRange) {
  const PipelineConfig defaults;
  std::set<std::string> names;
  for (const auto& p : pipeline_parameters()) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name;
    EXPECT_LE(p.min, p.max) << p.name;
    // The default itself must be settable: the table's range does not exclude it.
    PipelineConfig c;
    EXPECT_EQ(set_pipeline_parameter(c, p.name, get_pipeline_parameter(defaults, p.name)), "") << p.name;
  }
  EXPECT_GT(names.size(), 50u);
}

TEST(PipelineParameters, EveryEntrySetsTheFieldItNames) {
  // Two distinct probes inside each range (0.625 / 0.75 where they fit, else min + 1/4 and 1/2 of it).
  const auto probe = [](const irbl::app::ParameterInfo& p, int which) -> std::string {
    if (p.type == ParameterType::kFlag) return which == 0 ? "true" : "false";
    if (p.type == ParameterType::kCount) return std::to_string(static_cast<long long>(p.min) + 1 + which);
    const double a = which == 0 ? 0.625 : 0.75;
    if (a >= p.min && a <= p.max) return which == 0 ? "0.625" : "0.75";
    return get_pipeline_parameter(PipelineConfig{}, p.name) == "" ? "" : std::to_string(p.min + (p.max - p.min) * (which == 0 ? 0.25 : 0.5));
  };
  int checked = 0;
  for (const auto& p : pipeline_parameters()) {
    PipelineConfig c;
    const std::string v = probe(p, 0), v2 = probe(p, 1);
    ASSERT_EQ(set_pipeline_parameter(c, p.name, v), "") << p.name << " = " << v;
    const std::string got = get_pipeline_parameter(c, p.name);
    EXPECT_DOUBLE_EQ(p.type == ParameterType::kFlag ? (got == "true" ? 1.0 : 0.0) : std::stod(got),
                     p.type == ParameterType::kFlag ? 1.0 : std::stod(v)) << p.name;
    ASSERT_EQ(set_pipeline_parameter(c, std::string(p.name) + "=" + v2), "") << p.name << " = " << v2;
    const std::string got2 = get_pipeline_parameter(c, p.name);
    EXPECT_DOUBLE_EQ(p.type == ParameterType::kFlag ? (got2 == "true" ? 1.0 : 0.0) : std::stod(got2),
                     p.type == ParameterType::kFlag ? 0.0 : std::stod(v2)) << p.name;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(pipeline_parameters().size()));
}

TEST(PipelineParameters, NoTwoEntriesShareAField) {
  // Every real parameter gets its own value in one config; if two entries wrote one field, the
  // first would read back the second's value.
  PipelineConfig c;
  std::vector<std::pair<std::string, double>> want;
  std::size_t i = 0;
  for (const auto& p : pipeline_parameters()) {
    if (p.type != ParameterType::kReal) continue;
    const double v = p.min + (p.max - p.min) * (0.1 + 0.8 * static_cast<double>(i++) / 200.0);
    ASSERT_EQ(set_pipeline_parameter(c, p.name, std::to_string(v)), "") << p.name;
    want.emplace_back(p.name, std::stod(std::to_string(v)));
  }
  for (const auto& [name, v] : want) EXPECT_DOUBLE_EQ(std::stod(get_pipeline_parameter(c, name)), v) << name;
  EXPECT_GT(want.size(), 40u);
}

TEST(PipelineParameters, LandsInTheNamedMember) {
  PipelineConfig c;
  ASSERT_EQ(set_pipeline_parameter(c, "cell.d_u=0.45"), "");
  EXPECT_DOUBLE_EQ(c.cell.d_u, 0.45);
  ASSERT_EQ(set_pipeline_parameter(c, "waypoint.lookahead=5"), "");
  EXPECT_DOUBLE_EQ(c.waypoint.lookahead, 5.0);
  ASSERT_EQ(set_pipeline_parameter(c, "mpc.q_v=0.1"), "");
  for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(c.mpc.channel[static_cast<std::size_t>(k)].weights.q_v, 0.1);
  EXPECT_DOUBLE_EQ(c.mpc.channel[3].weights.q_v, PipelineConfig{}.mpc.channel[3].weights.q_v);  // heading untouched
  ASSERT_EQ(set_pipeline_parameter(c, "mpc.v_max_xy=3"), "");
  EXPECT_DOUBLE_EQ(c.mpc.channel[0].limits.v_max, 3.0);
  EXPECT_DOUBLE_EQ(c.mpc.channel[1].limits.v_max, 3.0);
  EXPECT_DOUBLE_EQ(c.mpc.channel[2].limits.v_max, PipelineConfig{}.mpc.channel[2].limits.v_max);
  ASSERT_EQ(set_pipeline_parameter(c, "tracker.max_blind_coast_s=10"), "");
  EXPECT_DOUBLE_EQ(c.tracker.max_blind_coast_s, 10.0);
  ASSERT_EQ(set_pipeline_parameter(c, "planner.heuristic_weight=1.1"), "");
  EXPECT_DOUBLE_EQ(c.replan.planner.heuristic_weight, 1.1);
  ASSERT_EQ(set_pipeline_parameter(c, "cell.ciri_max_iterations=6"), "");
  EXPECT_EQ(c.cell.ciri_max_iterations, 6u);
  EXPECT_FALSE(c.cell.ciri_line_seed);  // the cell keeps the needle unless switched
  ASSERT_EQ(set_pipeline_parameter(c, "cell.ciri_line_seed=true"), "");
  EXPECT_TRUE(c.cell.ciri_line_seed);
  ASSERT_EQ(set_pipeline_parameter(c, "pipeline.symmetric_cell_slab=true"), "");
  EXPECT_TRUE(c.symmetric_cell_slab);
}

TEST(PipelineParameters, BadInputIsAnErrorNamingTheKey) {
  PipelineConfig c;
  const PipelineConfig before;
  EXPECT_NE(set_pipeline_parameter(c, "cell.no_such=1").find("cell.no_such: unknown"), std::string::npos);
  EXPECT_NE(set_pipeline_parameter(c, "cell.d_u=abc").find("cell.d_u: must be a finite number"), std::string::npos);
  EXPECT_NE(set_pipeline_parameter(c, "cell.d_u=nan").find("cell.d_u"), std::string::npos);
  EXPECT_NE(set_pipeline_parameter(c, "cell.d_u=0.3x").find("cell.d_u"), std::string::npos);
  EXPECT_NE(set_pipeline_parameter(c, "cell.d_u=-1").find("cell.d_u: must be in [0, 5]"), std::string::npos);
  EXPECT_NE(set_pipeline_parameter(c, "cell.min_samples=2.5").find("non-negative integer"), std::string::npos);
  EXPECT_NE(set_pipeline_parameter(c, "pipeline.symmetric_cell_slab=yes").find("true or false"), std::string::npos);
  EXPECT_NE(set_pipeline_parameter(c, "cell.d_u").find("expected KEY=VALUE"), std::string::npos);
  EXPECT_NE(set_pipeline_parameter(c, "=1").find("expected KEY=VALUE"), std::string::npos);
  EXPECT_NE(set_pipeline_parameter(c, "cell.d_u=").find("cell.d_u"), std::string::npos);
  EXPECT_EQ(get_pipeline_parameter(c, "cell.no_such"), "");
  EXPECT_DOUBLE_EQ(c.cell.d_u, before.cell.d_u);  // nothing was set
}

}  // namespace
