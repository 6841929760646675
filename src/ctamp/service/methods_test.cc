#include "ctamp/service/methods.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "ctamp/common/error.h"

namespace ctamp::service {
namespace {

namespace fs = std::filesystem;

/// The field of the RpcError `f` throws; empty when it throws none.
template <typename F>
std::string RefusedField(F f) {
  try {
    f();
  } catch (const RpcError& e) {
    EXPECT_EQ(e.code, ErrorCode::kInvalidParams);
    return e.data.at("field").get<std::string>();
  }
  return {};
}

TEST(SolveOptionsFromParamsTest, ReadsTheCommandLineNamesWithItsDefaults) {
  const SolveOptions defaults = SolveOptionsFromParams(Json::object());
  EXPECT_EQ(defaults.search.algorithm, Algorithm::kSaf);
  EXPECT_EQ(defaults.planner.algorithm, PlannerAlgorithm::kRrtConnect);
  EXPECT_EQ(defaults.search.pick_samples, SearchOptions{}.pick_samples);
  EXPECT_TRUE(defaults.search.lookahead);
  EXPECT_TRUE(defaults.search.smooth);
  const SolveOptions o = SolveOptionsFromParams(Json{{"algorithm", "dfs"},
                                                     {"planner", "rrt"},
                                                     {"seed", 7},
                                                     {"max_configs", 500},
                                                     {"time_limit", 2.5},
                                                     {"pick_samples", 10},
                                                     {"instance_seed", 3},
                                                     {"no_lookahead", true},
                                                     {"no_smooth", true},
                                                     {"path_time_limit", 0.5},
                                                     {"ik_alternatives", 4}});
  EXPECT_EQ(o.search.algorithm, Algorithm::kDfs);
  EXPECT_EQ(o.planner.algorithm, PlannerAlgorithm::kRrt);
  EXPECT_EQ(o.search.seed, 7u);
  EXPECT_EQ(o.search.max_configs, 500);
  EXPECT_EQ(o.search.time_limit_s, 2.5);
  EXPECT_EQ(o.search.pick_samples, 10);
  EXPECT_EQ(o.search.instance_seed, 3u);
  EXPECT_FALSE(o.search.lookahead);
  EXPECT_FALSE(o.search.smooth);
  EXPECT_EQ(o.search.path_time_limit_s, 0.5);
  EXPECT_EQ(o.search.ik_alternatives, 4);
}

TEST(SolveOptionsFromParamsTest, RefusesBadValuesNamingTheParam) {
  EXPECT_EQ(RefusedField([] { SolveOptionsFromParams(Json{{"algorithm", "bfs"}}); }), "algorithm");
  EXPECT_EQ(RefusedField([] { SolveOptionsFromParams(Json{{"planner", 3}}); }), "planner");
  EXPECT_EQ(RefusedField([] { SolveOptionsFromParams(Json{{"seed", -1}}); }), "seed");
  EXPECT_EQ(RefusedField([] {
              SolveOptionsFromParams(Json{{"max_configs", 1.5}});
            }),
            "max_configs");
  EXPECT_EQ(RefusedField([] { SolveOptionsFromParams(Json{{"no_smooth", "yes"}}); }), "no_smooth");
  EXPECT_EQ(RefusedField([] {
              SolveOptionsFromParams(Json{{"time_limit", "soon"}});
            }),
            "time_limit");
  // A well-typed impossible value is an input error, as on the command line.
  EXPECT_THROW(SolveOptionsFromParams(Json{{"time_limit", -1}}), InputError);
}

TEST(LoadRequestProblemTest, TakesANameOrInlineTextButNeverBoth) {
  EXPECT_EQ(RefusedField([] {
              LoadRequestProblem(Json{{"sequence", "stacking"}}, nullptr);
            }),
            "scene");
  EXPECT_EQ(RefusedField([] {
              LoadRequestProblem(
                  Json{{"scene", "stacking"}, {"scene_yaml", "x"}, {"sequence", "stacking"}},
                  nullptr);
            }),
            "scene");
  EXPECT_EQ(RefusedField([] {
              LoadRequestProblem(Json{{"scene", "stacking"}}, nullptr);
            }),
            "sequence");
  EXPECT_EQ(RefusedField([] {
              LoadRequestProblem(Json{{"scene", 5}, {"sequence", "stacking"}}, nullptr);
            }),
            "scene");
  EXPECT_EQ(RefusedField([] {
              LoadRequestProblem(
                  Json{{"scene", "stacking"}, {"sequence", "stacking"}, {"object", {1}}}, nullptr);
            }),
            "object");
}

TEST(LoadRequestProblemTest, LoadsNamedFilesAndInlineTextAlike) {
  const RequestProblem named = LoadRequestProblem(
      Json{{"scene", "pick_place"}, {"sequence", "pick_place"}, {"object", "cup1=0.6,0.1,0.8,0"}},
      nullptr);
  std::ifstream scene_file(fs::path(CTAMP_DATA_DIR) / "scenes" / "pick_place.yaml");
  const std::string yaml((std::istreambuf_iterator<char>(scene_file)), {});
  const RequestProblem inline_text =
      LoadRequestProblem(Json{{"scene_yaml", yaml},
                              {"sequence_text", "pick left_hand top Oz1 cup1\n"},
                              {"object", {"cup1=0.6,0.1,0.8,0"}}},
                         nullptr);
  EXPECT_EQ(named.scene.name, inline_text.scene.name);
  EXPECT_EQ(named.objects, inline_text.objects);
  EXPECT_EQ(inline_text.scene.file, "<scene_yaml>");
  EXPECT_EQ(inline_text.sequence.file, "<sequence_text>");
  EXPECT_EQ(inline_text.sequence.actions.size(), 1u);
  EXPECT_EQ(named.sequence.actions.size(), 6u);
  try {
    LoadRequestProblem(
        Json{{"scene_yaml", yaml}, {"sequence_text", "pick left_hand top Oz1 cup9\n"}}, nullptr);
    ADD_FAILURE() << "cup9 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "<sequence_text>");
    EXPECT_EQ(e.line(), 1);
  }
}

TEST(LoadRequestProblemTest, NamedFilesMustLieUnderTheRoots) {
  const AllowedRoots data_only({fs::path(CTAMP_DATA_DIR)});
  EXPECT_NO_THROW(
      LoadRequestProblem(Json{{"scene", "stacking"}, {"sequence", "stacking"}}, &data_only));
  EXPECT_EQ(
      RefusedField([&] {
        LoadRequestProblem(Json{{"scene", "/etc/passwd"}, {"sequence", "stacking"}}, &data_only);
      }),
      "scene");
  EXPECT_EQ(RefusedField([&] {
              LoadRequestProblem(Json{{"scene", "stacking"},
                                      {"sequence", std::string(CTAMP_DATA_DIR) + "/../README.md"}},
                                 &data_only);
            }),
            "sequence");
}

}  // namespace
}  // namespace ctamp::service
