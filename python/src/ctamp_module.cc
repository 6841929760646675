// The `ctamp._ctamp` extension (docs/python.md): the library's loaders, filter, solve and plan
// for Python. Results cross as the JSON documents of io/results.h (the same serialisers as
// `--json` and the service), which ctamp/__init__.py turns into objects with numpy arrays.
// Long calls release the GIL; this file and the exception translator are the module's only
// boundary that catches.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ctamp/common/error.h"
#include "ctamp/io/plan_result.h"
#include "ctamp/io/results.h"
#include "ctamp/io/robot_info.h"
#include "ctamp/io/solution.h"
#include "ctamp/problem/problem.h"
#include "ctamp/reasoner/filter_report.h"
#include "ctamp/reasoner/reasoner.h"
#include "ctamp/service/methods.h"
#include "ctamp/task/plan_problem.h"

namespace py = pybind11;

namespace ctamp::python {
namespace {

/// A robot with its maps and IK solvers, loaded once.
struct PyRobot {
  std::unique_ptr<RobotSetup> setup;
  RobotFiles files;
};

/// A scene, the overrides applied to it, and its YAML text when it was given as text (plan
/// reads the scene's goal section from its file or text).
struct PyScene {
  Scene scene;
  std::vector<std::string> objects;
  std::optional<std::string> yaml;
};

/// A sequence and the scene it was parsed against (a sequence refers to the scene's objects).
struct PySequence {
  Sequence sequence;
  std::shared_ptr<const PyScene> scene;
};

/// A flag another thread sets to stop a running solve.
struct StopFlag {
  std::atomic<bool> flag{false};
};

/// ctamp.InputError. A plain pointer, never released: a static py::object would be destroyed
/// after the interpreter.
PyObject* g_input_error = nullptr;

void RaiseInputError(const std::string& message, const std::string& file, int line,
                     const std::string& field) {
  py::object error = py::reinterpret_borrow<py::object>(g_input_error)(message);
  error.attr("file") = file;
  error.attr("line") = line;
  error.attr("field") = field;
  PyErr_SetObject(g_input_error, error.ptr());
}

service::Json ParseOptions(const std::string& options_json) {
  return service::Json::parse(options_json);
}

/// A sequence is checked against the scene it was parsed with.
void RequireSameScene(const PyScene& scene, const PySequence& sequence) {
  if (sequence.scene.get() != &scene) {
    throw InputError(sequence.sequence.file.string(), 0, "scene",
                     "this sequence was parsed against another scene than the one given");
  }
}

std::string Filter(const PyRobot& robot, const PyScene& scene, const PySequence& sequence) {
  RequireSameScene(scene, sequence);
  const py::gil_scoped_release release;
  const FilterReport report =
      FilterSequence(robot.setup->robot, scene.scene, sequence.sequence, robot.setup->maps);
  return FilterReportToJson(report, scene.scene, sequence.sequence).dump();
}

std::pair<std::string, std::string> Solve(const PyRobot& robot, const PyScene& scene,
                                          const PySequence& sequence,
                                          const std::string& options_json, StopFlag* stop) {
  RequireSameScene(scene, sequence);
  SolveOptions options = service::SolveOptionsFromParams(ParseOptions(options_json));
  if (stop != nullptr) options.search.interrupt = &stop->flag;
  const py::gil_scoped_release release;
  const SolveReport report = SolveSequence(*robot.setup, scene.scene, sequence.sequence, options);
  const SolutionContext context{.robot = &robot.setup->robot,
                                .scene = &scene.scene,
                                .sequence = &sequence.sequence,
                                .options = &options.search,
                                .overrides = &scene.objects};
  return {SolveReportToJson(report, scene.scene, sequence.sequence, options.search).dump(),
          SolutionToJson(context, report.result).dump()};
}

/// `ctamp plan --json` for the inputs and options of `params_json` (the service's plan params;
/// `scene`, when given, stands for scene_yaml or scene and object), and the solution document
/// ("{}" unless solved with a scene).
std::pair<std::string, std::string> Plan(const PyRobot& robot, const PyScene* scene,
                                         const std::string& params_json, StopFlag* stop) {
  service::Json params = ParseOptions(params_json);
  if (scene != nullptr) {
    if (scene->yaml) {
      params["scene_yaml"] = *scene->yaml;
    } else {
      params["scene"] = scene->scene.file.string();
    }
    params["object"] = scene->objects;
  }
  const task::PlanProblemSpec spec = service::PlanSpecFromParams(params, nullptr);
  task::LoopOptions options = service::PlanOptionsFromParams(params);
  if (stop != nullptr) {
    options.plan.interrupt = &stop->flag;
    options.solve.search.interrupt = &stop->flag;
  }
  const py::gil_scoped_release release;
  const task::PlanProblem problem = task::LoadPlanProblem(spec);
  const task::LoopResult result = task::RunPlanProblem(problem, robot.setup.get(), options);
  const std::optional<nlohmann::json> solution =
      PlanSolutionToJson(result, problem, robot.setup->robot, options.solve.search, spec.objects);
  return {PlanResultToJson(result.plan.summary, result.plan_text).dump(),
          solution ? solution->dump() : "{}"};
}

}  // namespace
}  // namespace ctamp::python

PYBIND11_MODULE(_ctamp, m) {
  using namespace ctamp;
  using namespace ctamp::python;
  m.doc() = "The compiled part of ctamp; use the `ctamp` package (docs/python.md).";

  g_input_error = PyErr_NewExceptionWithDoc(
      "ctamp.InputError",
      "Bad input: file, line and field name what is wrong (exit code 2 on the command line).",
      PyExc_ValueError, nullptr);
  m.attr("InputError") = py::reinterpret_borrow<py::object>(g_input_error);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      RaiseInputError(e.what(), e.file(), e.line(), e.field());
    } catch (const service::RpcError& e) {
      const std::string field = e.data.is_object() ? e.data.value("field", "") : "";
      RaiseInputError(e.message, "", 0, field);
    } catch (const service::Json::exception& e) {
      RaiseInputError(std::string("options: ") + e.what(), "", 0, "options");
    }
  });

  py::class_<StopFlag>(m, "StopFlag",
                       "A flag that stops a running solve or plan from another thread.")
      .def(py::init<>())
      .def(
          "set", [](StopFlag& s) { s.flag.store(true); },
          "Stop the solves and plans given this flag.")
      .def(
          "clear", [](StopFlag& s) { s.flag.store(false); }, "Reset the flag.")
      .def(
          "is_set", [](const StopFlag& s) { return s.flag.load(); }, "True once set.");

  py::class_<PyRobot>(m, "Robot", "A robot with its kinematic maps, loaded once.")
      .def(py::init([](const std::optional<std::string>& urdf,
                       const std::optional<std::string>& profile,
                       const std::optional<std::string>& maps) {
             auto robot = std::make_unique<PyRobot>();
             robot->files = {.urdf = urdf.value_or(""), .profile = profile.value_or("")};
             const RobotFiles files = ResolveRobotFiles(robot->files);
             const py::gil_scoped_release release;
             robot->setup = LoadRobotSetup(files.urdf, files.profile, maps.value_or(""));
             return robot;
           }),
           py::arg("urdf") = py::none(), py::arg("profile") = py::none(),
           py::arg("maps") = py::none(),
           "Loads the robot (default: the shipped one) and its maps (`maps`, or the cache, "
           "built when missing).")
      .def_property_readonly(
          "name", [](const PyRobot& r) { return r.setup->robot.name(); }, "The robot's name.")
      .def_property_readonly(
          "identity", [](const PyRobot& r) { return r.setup->robot.identity(); },
          "The robot's identity (the maps' check).")
      .def(
          "info_json",
          [](const PyRobot& r) {
            return RobotInfoToJson(r.setup->robot, ResolveRobotFiles(r.files)).dump();
          },
          "`ctamp robot info --json` as a JSON string.");

  py::class_<PyScene, std::shared_ptr<PyScene>>(m, "Scene", "A scene (docs/formats/scene.md).")
      .def_static(
          "load",
          [](const std::string& name_or_path, const std::vector<std::string>& objects) {
            return std::make_shared<PyScene>(
                PyScene{LoadSceneWithOverrides(name_or_path, objects), objects, std::nullopt});
          },
          py::arg("name_or_path"), py::arg("objects") = std::vector<std::string>{},
          "A scene file, or the name of a shipped scene, with NAME=x,y,z,yaw overrides.")
      .def_static(
          "from_yaml",
          [](const std::string& yaml, const std::vector<std::string>& objects,
             const std::string& file) {
            return std::make_shared<PyScene>(
                PyScene{SceneFromYaml(yaml, file, objects), objects, yaml});
          },
          py::arg("yaml"), py::arg("objects") = std::vector<std::string>{},
          py::arg("file") = "<scene_yaml>", "A scene from YAML text; `file` names it in errors.")
      .def_property_readonly(
          "name", [](const PyScene& s) { return s.scene.name; }, "The scene's name.")
      .def_property_readonly(
          "file", [](const PyScene& s) { return s.scene.file.string(); }, "Its file.")
      .def_property_readonly(
          "objects", [](const PyScene& s) { return s.objects; }, "The overrides applied.")
      .def_property_readonly(
          "object_names",
          [](const PyScene& s) {
            std::vector<std::string> names;
            for (const MovableObject& o : s.scene.objects) names.push_back(o.name);
            return names;
          },
          "The movable objects.");

  py::class_<PySequence>(m, "Sequence", "An action sequence (docs/formats/sequence.md).")
      .def_static(
          "load",
          [](const std::string& name_or_path, const std::shared_ptr<PyScene>& scene) {
            return PySequence{
                LoadSequence(ResolveDataFile(name_or_path, DataKind::kSequence), scene->scene),
                scene};
          },
          py::arg("name_or_path"), py::arg("scene"),
          "A sequence file, or the name of a shipped sequence, against `scene`.")
      .def_static(
          "from_text",
          [](const std::string& text, const std::shared_ptr<PyScene>& scene,
             const std::string& file) {
            return PySequence{ParseSequence(text, file, scene->scene), scene};
          },
          py::arg("text"), py::arg("scene"), py::arg("file") = "<sequence_text>",
          "A sequence from its text against `scene`; `file` names it in errors.")
      .def_property_readonly(
          "file", [](const PySequence& s) { return s.sequence.file.string(); }, "Its file.")
      .def_property_readonly(
          "actions",
          [](const PySequence& s) {
            std::vector<std::string> texts;
            for (const Action& a : s.sequence.actions) texts.push_back(a.text);
            return texts;
          },
          "The actions' text, in order.");

  m.def("filter_json", &Filter, py::arg("robot"), py::arg("scene"), py::arg("sequence"),
        "`ctamp filter --json` for these inputs, as a JSON string (GIL released).");
  m.def("solve_json", &Solve, py::arg("robot"), py::arg("scene"), py::arg("sequence"),
        py::arg("options_json"), py::arg("stop") = nullptr,
        "`ctamp solve --json` and the solution document, as JSON strings (GIL released).");
  m.def(
      "solve_option_names", [] { return service::SolveOptionNames(); },
      "The keyword options solve takes.");
  m.def("plan_json", &Plan, py::arg("robot"), py::arg("scene"), py::arg("params_json"),
        py::arg("stop") = nullptr,
        "`ctamp plan --json` and the solution document, as JSON strings (GIL released); "
        "`scene` (or None) stands for the params' scene.");
  m.def(
      "plan_option_names", [] { return service::PlanOptionNames(); },
      "The keyword options plan takes.");
}
