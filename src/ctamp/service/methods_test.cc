#include "ctamp/service/methods.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "ctamp/common/error.h"
#include "ctamp/io/plan_result.h"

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

std::string ReadText(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), {}};
}

const fs::path kPddl = fs::path(CTAMP_TEST_DATA_DIR) / "pddl";

/// The Sussman anomaly as inline PDDL text: planned without a scene, so without a robot.
Json SussmanParams() {
  return Json{{"domain_text", ReadText(kPddl / "blocksworld_domain.pddl")},
              {"problem_text", ReadText(kPddl / "blocksworld_sussman.pddl")}};
}

Json Call(const MethodTable& methods, const std::string& method, const Json& params,
          const std::atomic<bool>* stop) {
  return Dispatch(methods, Request{.id = 1, .method = method, .params = params},
                  RequestContext{.stop = stop});
}

TEST(PlanOptionsFromParamsTest, ReadsPlansCommandLineNamesWithItsDefaults) {
  const task::LoopOptions defaults = PlanOptionsFromParams(Json::object());
  EXPECT_EQ(defaults.plan.max_length, task::PlanOptions{}.max_length);
  EXPECT_TRUE(defaults.plan.prefix_filter);
  EXPECT_TRUE(defaults.plan.partial_order_reduction);
  EXPECT_TRUE(defaults.plan.adaptive_prefix_filter);
  EXPECT_FALSE(defaults.plan.prefix_filter_by_search);
  EXPECT_EQ(defaults.plan.time_limit_s, 0);
  EXPECT_EQ(defaults.solve.search.algorithm, Algorithm::kSaf);
  EXPECT_EQ(defaults.solve.search.time_limit_s, SearchOptions{}.time_limit_s);
  const task::LoopOptions o = PlanOptionsFromParams(Json{{"max_length", 5},
                                                         {"algorithm", "dfs"},
                                                         {"no_prefix_filter", true},
                                                         {"eager_prefix_filter", true},
                                                         {"no_reduction", true},
                                                         {"time_limit", 30},
                                                         {"plan_time_limit", 3},
                                                         {"plan_budget", 0},
                                                         {"max_configs", 200},
                                                         {"seed", 4},
                                                         {"path_time_limit", 0.5},
                                                         {"pick_samples", 6},
                                                         {"place_samples", 7},
                                                         {"regrasp_samples", 8}});
  EXPECT_EQ(o.plan.max_length, 5);
  EXPECT_FALSE(o.plan.prefix_filter);
  EXPECT_FALSE(o.plan.adaptive_prefix_filter);
  EXPECT_FALSE(o.plan.prefix_filter_by_search);
  EXPECT_FALSE(o.plan.partial_order_reduction);
  // time_limit bounds the whole loop, as `ctamp plan --time-limit`, not one search.
  EXPECT_EQ(o.plan.time_limit_s, 30);
  EXPECT_EQ(o.solve.search.time_limit_s, SearchOptions{}.time_limit_s);
  EXPECT_EQ(o.plan.plan_time_limit_s, 3);
  EXPECT_EQ(o.plan.plan_budget_s, 0);
  EXPECT_EQ(o.solve.search.algorithm, Algorithm::kDfs);
  EXPECT_EQ(o.solve.search.max_configs, 200);
  EXPECT_EQ(o.solve.search.seed, 4u);
  EXPECT_EQ(o.solve.search.path_time_limit_s, 0.5);
  EXPECT_EQ(o.solve.search.pick_samples, 6);
  EXPECT_EQ(o.solve.search.place_samples, 7);
  EXPECT_EQ(o.solve.search.regrasp_samples, 8);
  EXPECT_EQ(RefusedField([] {
              PlanOptionsFromParams(Json{{"max_length", "long"}});
            }),
            "max_length");
  EXPECT_EQ(RefusedField([] { PlanOptionsFromParams(Json{{"algorithm", "bfs"}}); }), "algorithm");
  EXPECT_THROW(PlanOptionsFromParams(Json{{"plan_time_limit", -1}}), InputError);
  EXPECT_TRUE(
      PlanOptionsFromParams(Json{{"prefix_filter_by_search", true}}).plan.prefix_filter_by_search);
  // By-search filtering needs the adaptive prefix filter (PlanOptions::Validate).
  EXPECT_THROW(
      PlanOptionsFromParams(Json{{"eager_prefix_filter", true}, {"prefix_filter_by_search", true}}),
      InputError);
}

TEST(PlanSpecFromParamsTest, NamedFilesMustLieUnderTheRoots) {
  const AllowedRoots data_only({fs::path(CTAMP_DATA_DIR)});
  EXPECT_NO_THROW(task::LoadPlanProblem(
      PlanSpecFromParams(Json{{"scene", "regrasp"}, {"goal", "regrasp_tray"}}, &data_only)));
  EXPECT_EQ(RefusedField([&] {
              task::LoadPlanProblem(PlanSpecFromParams(
                  Json{{"scene", "regrasp"}, {"goal", "/etc/passwd"}}, &data_only));
            }),
            "goal");
  const Json outside{{"domain", (kPddl / "blocksworld_domain.pddl").string()},
                     {"problem", (kPddl / "blocksworld_sussman.pddl").string()}};
  EXPECT_NO_THROW(task::LoadPlanProblem(PlanSpecFromParams(outside, nullptr)));
  EXPECT_EQ(RefusedField([&] { task::LoadPlanProblem(PlanSpecFromParams(outside, &data_only)); }),
            "domain");
  EXPECT_EQ(RefusedField([&] {
              task::LoadPlanProblem(PlanSpecFromParams(
                  Json{{"scene", std::string(CTAMP_DATA_DIR) + "/../README.md"}}, &data_only));
            }),
            "scene");
  EXPECT_EQ(RefusedField([] { PlanSpecFromParams(Json{{"goal_yaml", 3}}, nullptr); }), "goal_yaml");
}

TEST(PlanMethodTest, AnswersThePlanResultDocument) {
  const MethodTable methods = MakeMethods({});
  const std::atomic<bool> stop{false};
  const Json answer = Call(methods, "plan", SussmanParams(), &stop);
  ASSERT_TRUE(answer.contains("result")) << answer.dump();
  const Json& result = answer["result"];
  EXPECT_EQ(result["format"], "ctamp-plan-result");
  EXPECT_EQ(result["outcome"], "solved");
  EXPECT_EQ(result["length"], 6);
  const task::PlanProblem problem =
      task::LoadPlanProblem(PlanSpecFromParams(SussmanParams(), nullptr));
  const task::LoopResult direct = task::RunPlanProblem(problem, nullptr, {});
  EXPECT_EQ(result["plan"], PlanResultToJson(direct.plan.summary, direct.plan_text)["plan"]);

  Json bounded = SussmanParams();
  bounded["max_length"] = 5;
  EXPECT_EQ(Call(methods, "plan", bounded, &stop)["result"]["outcome"], "infeasible");
  Json unknown = SussmanParams();
  unknown["trace"] = "/tmp/trace";
  EXPECT_EQ(Call(methods, "plan", unknown, &stop)["error"]["data"]["field"], "trace");
}

TEST(PlanMethodTest, ItsStopFlagStopsThePlanner) {
  const MethodTable methods = MakeMethods({});
  const std::atomic<bool> stop{true};
  const Json answer = Call(methods, "plan", SussmanParams(), &stop);
  ASSERT_TRUE(answer.contains("result")) << answer.dump();
  EXPECT_EQ(answer["result"]["outcome"], "interrupted");
}

TEST(PlanMethodTest, ABadGoalIsInvalidParamsWithFileLineAndField) {
  const MethodTable methods = MakeMethods({});
  const std::atomic<bool> stop{false};
  const Json answer = Call(
      methods, "plan",
      Json{{"scene", "regrasp"}, {"goal_yaml", "goal:\n  - {object: cup7, on: tray}\n"}}, &stop);
  ASSERT_TRUE(answer.contains("error")) << answer.dump();
  EXPECT_EQ(answer["error"]["code"], static_cast<int>(ErrorCode::kInvalidParams));
  EXPECT_EQ(answer["error"]["data"]["file"], "<goal_yaml>");
  EXPECT_EQ(answer["error"]["data"]["line"], 2);
  EXPECT_EQ(answer["error"]["data"]["field"], "goal[0].object");
  const Json no_goal = Call(methods, "plan", Json{{"scene", "regrasp"}}, &stop);
  EXPECT_EQ(no_goal["error"]["data"]["field"], "goal");

  // A goal file on disk: the goal's field names stay, the name found in the file does not.
  const fs::path file = fs::temp_directory_path() / "ctamp_methods_test_goal.yaml";
  std::ofstream(file) << "goal:\n  - {object: cup7, on: tray}\n";
  const Json on_disk =
      Call(methods, "plan", Json{{"scene", "regrasp"}, {"goal", file.string()}}, &stop);
  fs::remove(file);
  ASSERT_TRUE(on_disk.contains("error")) << on_disk.dump();
  EXPECT_EQ(on_disk["error"]["data"]["file"], file.string());
  EXPECT_EQ(on_disk["error"]["data"]["line"], 2);
  EXPECT_EQ(on_disk["error"]["data"]["field"], "goal[0].object");
  EXPECT_EQ(on_disk.dump().find("cup7"), std::string::npos) << on_disk.dump();
}

}  // namespace
}  // namespace ctamp::service
