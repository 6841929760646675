#include "ctamp/viz/viewer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "ctamp/collision/fcl_world.h"
#include "ctamp/common/atomic_file.h"
#include "ctamp/common/error.h"
#include "ctamp/viz/viewer_bundle.h"

namespace ctamp {
namespace {

using nlohmann::json;

std::string_view OwnerName(ShapePose::Owner owner) {
  switch (owner) {
    case ShapePose::Owner::kRobot:
      return "robot";
    case ShapePose::Owner::kHand:
      return "hand";
    case ShapePose::Owner::kFixedBody:
      return "fixed";
    case ShapePose::Owner::kObject:
      return "object";
  }
  return "robot";
}

std::string_view TypeName(CollisionShape::Type type) {
  switch (type) {
    case CollisionShape::Type::kBox:
      return "box";
    case CollisionShape::Type::kCylinder:
      return "cylinder";
    case CollisionShape::Type::kSphere:
      return "sphere";
    case CollisionShape::Type::kCapsule:
      return "capsule";
    case CollisionShape::Type::kMesh:
      return "mesh";
  }
  return "box";
}

class Rounder {
 public:
  explicit Rounder(int decimals) : scale_(std::pow(10.0, decimals)) {}
  double operator()(double v) const {
    const double r = std::round(v * scale_) / scale_;
    return r == 0 ? 0.0 : r;  // no "-0.0"
  }
  // (x, y, z, w, qx, qy, qz) with w >= 0, appended to `out`.
  void Pose(const Eigen::Isometry3d& X, std::vector<double>* out) const {
    Eigen::Quaterniond q(X.linear());
    q.normalize();
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    const Eigen::Vector3d& p = X.translation();
    for (double v : {p.x(), p.y(), p.z(), q.w(), q.x(), q.y(), q.z()}) out->push_back((*this)(v));
  }

 private:
  double scale_;
};

std::string HtmlEscape(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A point of view from the front right, above, that frames every shape of the first frame.
json Camera(const std::vector<ShapePose>& shapes) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (const ShapePose& s : shapes) {
    const double r = s.shape.type == CollisionShape::Type::kBox
                         ? 0.5 * s.shape.size.norm()
                         : s.shape.size.x() + 0.5 * s.shape.size.y();
    lo = lo.cwiseMin(s.X_WS.translation() - Eigen::Vector3d::Constant(r));
    hi = hi.cwiseMax(s.X_WS.translation() + Eigen::Vector3d::Constant(r));
  }
  if (shapes.empty()) {
    lo.setZero();
    hi.setOnes();
  }
  const Eigen::Vector3d target = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * (hi - lo).norm(), 0.3);
  const Eigen::Vector3d eye = target + 1.8 * radius * Eigen::Vector3d(1.0, -0.7, 0.6).normalized();
  return {{"target", {target.x(), target.y(), target.z()}}, {"eye", {eye.x(), eye.y(), eye.z()}}};
}

std::string OutcomeText(const ReplayResult& replay) {
  if (replay.outcome == "solved") {
    return fmt::format("solved: {} action{}, {:.1f} s of motion", replay.steps.size(),
                       replay.steps.size() == 1 ? "" : "s", replay.duration_s);
  }
  return replay.message.empty() ? replay.outcome : replay.outcome + ": " + replay.message;
}

// Where the culprit action of a rejection puts or takes its object: a place's location, the
// object a stack puts it on, the recipient of a pour.
struct ActionTarget {
  std::string location;
  std::string object;
};
ActionTarget CulpritTarget(const Action& action) {
  ActionTarget target;
  if (!action.location.empty()) {
    target.location = action.location;
  } else if (!action.below.empty()) {
    target.object = action.below;
  } else {
    target.object = action.target;  // empty unless a pour
  }
  return target;
}

}  // namespace

void ViewerOptions::Validate() const {
  replay.Validate();
  if (decimals < 3 || decimals > 9) {
    throw InputError("ViewerOptions", 0, "decimals", fmt::format("not in [3, 9]: {}", decimals));
  }
}

std::string ViewerSummary::BriefReport() const {
  return fmt::format("{}: {} frames ({:.1f} s), {} shapes ({} robot, {} moving), {:.0f} KB",
                     outcome, frames, duration_s, shapes, robot_shapes, moving_shapes,
                     html_bytes / 1024.0);
}

json ViewerData(const ViewerInputs& inputs, const ViewerOptions& options, ViewerSummary* summary) {
  CTAMP_DEMAND(inputs.robot && inputs.scene && inputs.solution);
  options.Validate();
  const RobotModel& robot = *inputs.robot;
  const Scene& scene = *inputs.scene;
  const json& solution = *inputs.solution;
  const ReplayResult replay =
      ReplaySolution(solution, inputs.solution_file, robot, scene, options.replay);
  const Sequence* sequence = inputs.sequence;
  if (sequence != nullptr) {
    for (const ReplayStep& step : replay.steps) {
      if (step.action < 1 || step.action > static_cast<int>(sequence->actions.size()) ||
          sequence->actions[step.action - 1].text != step.text) {
        throw InputError(inputs.solution_file, 0, "steps",
                         fmt::format("action {} '{}' is not in sequence {}", step.action, step.text,
                                     sequence->file.string()));
      }
    }
  }

  // Every shape in every frame.
  const FclCollisionWorld world(robot, scene);
  std::vector<std::vector<ShapePose>> poses;
  poses.reserve(replay.frames.size());
  for (const ReplayFrame& frame : replay.frames) poses.push_back(world.ShapePoses(frame.world));
  const std::vector<ShapePose>& first = poses.front();
  const Rounder round(options.decimals);
  std::vector<std::vector<double>> rounded(poses.size());
  for (std::size_t f = 0; f < poses.size(); ++f) {
    CTAMP_DEMAND(poses[f].size() == first.size());
    for (const ShapePose& s : poses[f]) round.Pose(s.X_WS, &rounded[f]);
  }

  // The culprit of a rejection and its object.
  json culprit = nullptr;
  std::string culprit_object;
  ActionTarget target;
  if (replay.culprit_action > 0) {
    const int k = replay.culprit_action;
    std::string what = fmt::format("action {}", k);
    if (sequence != nullptr) {
      if (k > static_cast<int>(sequence->actions.size())) {
        throw InputError(
            inputs.solution_file, 0, "summary.culprit_action",
            fmt::format("{} is beyond the sequence's {} actions", k, sequence->actions.size()));
      }
      const Action& action = sequence->actions[k - 1];
      culprit_object = action.object;
      what = fmt::format("action {} (line {}) '{}'", k, action.line, action.text);
      culprit = {
          {"action", k}, {"line", action.line}, {"text", action.text}, {"object", culprit_object}};
      target = CulpritTarget(action);
    } else {
      culprit = {{"action", k}, {"line", 0}, {"text", ""}, {"object", ""}};
    }
    std::string target_text;
    if (!target.location.empty()) {
      const Location* l = scene.FindLocation(target.location);
      CTAMP_DEMAND(l != nullptr);
      const Eigen::Vector3d& p = l->X_WL.translation();
      target_text = fmt::format(
          " Its target location {} (x {:.2f} to {:.2f}, y {:.2f} to {:.2f}, surface z {:.2f}) "
          "is outlined in red.",
          l->name, p.x() - l->half_size.x(), p.x() + l->half_size.x(), p.y() - l->half_size.y(),
          p.y() + l->half_size.y(), p.z());
    } else if (!target.object.empty()) {
      target_text = fmt::format(" Its target object {} is shown in orange.", target.object);
    }
    culprit["reason"] = replay.message;
    culprit["target_location"] = target.location;
    culprit["target_object"] = target.object;
    culprit["explanation"] = fmt::format(
        "Rejected before any search: the constraints of actions 1 to {} have no solution "
        "(initial filtering). {} is the first action that makes them inconsistent{}.{}",
        k, what,
        culprit_object.empty() ? std::string()
                               : fmt::format("; its object {} is shown in red", culprit_object),
        target_text);
  }

  ViewerSummary s;
  json shapes = json::array();
  int tracks = 0;
  std::vector<int> track_of(first.size(), -1);
  for (std::size_t i = 0; i < first.size(); ++i) {
    const ShapePose& shape = first[i];
    json entry = {
        {"name", shape.name},
        {"owner", OwnerName(shape.owner)},
        {"type", TypeName(shape.shape.type)},
        {"size",
         {round(shape.shape.size.x()), round(shape.shape.size.y()), round(shape.shape.size.z())}}};
    if (shape.shape.type == CollisionShape::Type::kMesh) {
      // The triangles in the shape frame: vertices as flat x, y, z triples (mm precision).
      json vertices = json::array(), triangles = json::array();
      for (const auto& v : shape.shape.mesh->vertices) {
        for (int d = 0; d < 3; ++d) vertices.push_back(std::round(v[d] * 1e4) / 1e4);
      }
      for (const auto& t : shape.shape.mesh->triangles) {
        for (int d = 0; d < 3; ++d) triangles.push_back(t[d]);
      }
      entry["vertices"] = std::move(vertices);
      entry["triangles"] = std::move(triangles);
    }
    if (shape.owner == ShapePose::Owner::kObject && shape.name == culprit_object) {
      entry["culprit"] = true;
    }
    if (shape.owner == ShapePose::Owner::kObject && !target.object.empty() &&
        shape.name == target.object) {
      entry["culprit_target"] = true;
    }
    if (shape.owner == ShapePose::Owner::kRobot || shape.owner == ShapePose::Owner::kHand) {
      ++s.robot_shapes;
    }
    const auto begin = rounded[0].begin() + 7 * i;
    bool moves = false;
    for (std::size_t f = 1; f < rounded.size() && !moves; ++f) {
      moves = !std::equal(begin, begin + 7, rounded[f].begin() + 7 * i);
    }
    if (moves) {
      track_of[i] = tracks;
      entry["track"] = tracks++;
    } else {
      entry["pose"] = std::vector<double>(begin, begin + 7);
    }
    shapes.push_back(std::move(entry));
  }

  json frames = json::array();
  for (std::size_t f = 0; f < replay.frames.size(); ++f) {
    std::vector<double> moving;
    moving.reserve(7 * tracks);
    for (std::size_t i = 0; i < first.size(); ++i) {
      if (track_of[i] < 0) continue;
      const auto begin = rounded[f].begin() + 7 * i;
      moving.insert(moving.end(), begin, begin + 7);
    }
    frames.push_back({{"t", round(replay.frames[f].t)},
                      {"step", replay.frames[f].step},
                      {"poses", std::move(moving)}});
  }

  json steps = json::array();
  for (const ReplayStep& step : replay.steps) {
    steps.push_back({{"action", step.action},
                     {"line", step.line},
                     {"text", step.text},
                     {"kind", step.kind},
                     {"arm", std::string(ToString(step.arm))},
                     {"object", step.object}});
  }
  json lines = json::array();
  if (sequence != nullptr) {
    for (std::size_t i = 0; i < sequence->actions.size(); ++i) {
      const Action& a = sequence->actions[i];
      lines.push_back({{"action", static_cast<int>(i) + 1}, {"line", a.line}, {"text", a.text}});
    }
  } else {
    for (const ReplayStep& step : replay.steps) {
      lines.push_back({{"action", step.action}, {"line", step.line}, {"text", step.text}});
    }
  }
  json locations = json::array();
  for (const Location& l : scene.locations) {
    std::vector<double> pose;
    round.Pose(l.X_WL, &pose);
    json entry = {{"name", l.name},
                  {"body", l.body},
                  {"size", {round(2 * l.half_size.x()), round(2 * l.half_size.y())}},
                  {"pose", std::move(pose)}};
    if (l.name == target.location) entry["culprit_target"] = true;
    locations.push_back(std::move(entry));
  }
  json boxes = json::array();
  for (const TcpBox& b : inputs.tcp_boxes) {
    if (!b.box.lo.allFinite() || !b.box.hi.allFinite()) continue;
    boxes.push_back({{"action", b.action},
                     {"lo", {round(b.box.lo.x()), round(b.box.lo.y()), round(b.box.lo.z())}},
                     {"hi", {round(b.box.hi.x()), round(b.box.hi.y()), round(b.box.hi.z())}}});
  }

  std::string title = options.title;
  if (title.empty()) {
    title = fmt::format(
        "{} in scene {}",
        std::filesystem::path(solution.value("sequence", std::string("plan"))).stem().string(),
        std::filesystem::path(solution.value("scene", scene.name)).stem().string());
  }
  json data = {{"format", "ctamp-viewer"},
               {"version", 1},
               {"title", title},
               {"robot", robot.name()},
               {"scene", scene.name},
               {"outcome", replay.outcome},
               {"outcome_text", OutcomeText(replay)},
               {"duration", round(replay.duration_s)},
               {"camera", Camera(first)},
               {"shapes", std::move(shapes)},
               {"locations", std::move(locations)},
               {"frames", std::move(frames)},
               {"steps", std::move(steps)},
               {"lines", std::move(lines)},
               {"culprit", culprit},
               {"tcp_boxes", std::move(boxes)},
               {"tcp_boxes_note", inputs.tcp_boxes.empty()
                                      ? std::string("no TCP boxes: run ctamp view with --filter")
                                      : inputs.tcp_boxes_note}};
  s.frames = static_cast<int>(replay.frames.size());
  s.shapes = static_cast<int>(first.size());
  s.moving_shapes = tracks;
  s.duration_s = replay.duration_s;
  s.outcome = replay.outcome;
  if (summary != nullptr) *summary = s;
  return data;
}

std::string ViewerHtml(const json& data) {
  // '<' only occurs inside JSON strings, where \u003c means the same: nothing in the data can
  // end the <script> element.
  std::string blob;
  for (char c : data.dump()) {
    if (c == '<') {
      blob += "\\u003c";
    } else {
      blob += c;
    }
  }
  const std::string title = HtmlEscape(data.value("title", std::string("ctamp")));
  std::string html;
  html += R"html(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="generator" content="ctamp view">
<title>)html";
  html += title;
  html += R"html( - ctamp</title>
<style>
  html, body { margin: 0; height: 100%; overflow: hidden; font: 13px/1.35 system-ui, sans-serif; color: #1d2329; }
  #view { position: absolute; inset: 0; }
  #panel { position: absolute; top: 10px; left: 10px; width: 340px; max-height: calc(100% - 20px); overflow: auto;
           background: rgba(255, 255, 255, 0.9); border-radius: 6px; padding: 10px 12px; box-shadow: 0 1px 4px rgba(0,0,0,.25); }
  h1 { font-size: 15px; margin: 0 0 4px; }
  #outcome.good { color: #2e7d32; } #outcome.bad { color: #c62828; }
  #controls { display: flex; align-items: center; gap: 8px; margin: 8px 0; }
  #slider { flex: 1; }
  #time { font-variant-numeric: tabular-nums; white-space: nowrap; }
  #action { font-family: ui-monospace, monospace; margin: 6px 0; min-height: 1.3em; }
  #culprit { background: #ffebee; border-left: 3px solid #e53935; padding: 6px 8px; margin: 6px 0; }
  #reason, #target { margin-top: 4px; font-family: ui-monospace, monospace; font-size: 12px; }
  ol { font-family: ui-monospace, monospace; font-size: 12px; padding-left: 26px; margin: 6px 0; }
  li.done { color: #7b8590; } li.current { font-weight: bold; background: #fff3e0; }
  li.culprit { color: #c62828; font-weight: bold; }
  #status { position: absolute; right: 8px; bottom: 6px; font-size: 11px; color: #5f6b76; }
  #legend { margin-top: 6px; } #legend span { display: inline-block; width: 10px; height: 10px; margin: 0 3px 0 6px; border-radius: 2px; }
</style>
</head>
<body>
<div id="view"></div>
<div id="panel">
  <h1 id="title"></h1>
  <div id="outcome"></div>
  <div id="controls">
    <button id="play" type="button">play</button>
    <input id="slider" type="range" min="0" max="1000" value="0" aria-label="time">
    <span id="time"></span>
  </div>
  <label id="boxes-label"><input id="boxes" type="checkbox"> TCP interval boxes (filter)</label>
  <div id="action"></div>
  <div id="culprit" hidden></div>
  <ol id="lines"></ol>
  <div id="legend"></div>
</div>
<div id="status">loading</div>
<script type="application/json" id="ctamp-data">)html";
  html += blob;
  html += "</script>\n<script>\n";
  html += ViewerBundle();
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

ViewerSummary WriteViewer(const std::filesystem::path& out, const ViewerInputs& inputs,
                          const ViewerOptions& options) {
  ViewerSummary summary;
  const std::string html = ViewerHtml(ViewerData(inputs, options, &summary));
  summary.html_bytes = html.size();
  WriteFileAtomically(out, html);
  return summary;
}

std::vector<TcpBox> FilteredTcpBoxes(const Scene& scene, const Sequence& sequence,
                                     const KinematicBounds& bounds, int culprit_action,
                                     const NetworkOptions& network_options,
                                     const FilterOptions& filter_options, FilterSummary* summary) {
  const auto filter = [&](const ConstraintNetwork& network, DomainList* domains) {
    *domains = InitialDomains(network);
    const FilterSummary s = FilterDomainList(network, bounds, filter_options, domains);
    if (summary != nullptr) *summary = s;
    return s.status == FilterSummary::Status::kConsistent;
  };
  const int n = static_cast<int>(sequence.actions.size());
  ConstraintNetwork network = BuildNetwork(scene, sequence, network_options);
  DomainList domains;
  if (!filter(network, &domains)) {
    if (culprit_action <= 1 || culprit_action > n) return {};
    network = BuildNetworkPrefix(scene, sequence, culprit_action - 1, network_options);
    if (!filter(network, &domains)) return {};
  }
  std::vector<TcpBox> out;
  for (std::size_t a = 0; a < network.actions.size(); ++a) {
    const std::array<int, 4>& tcp = network.actions[a].tcp;
    if (tcp[0] < 0 || tcp[1] < 0 || tcp[2] < 0) continue;
    TcpBox box{.action = static_cast<int>(a) + 1,
               .box = {Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
                       Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())}};
    for (const Domain& d : domains) {
      for (int c = 0; c < 3; ++c) {
        box.box.lo[c] = std::min(box.box.lo[c], d.lo[tcp[c]]);
        box.box.hi[c] = std::max(box.box.hi[c], d.hi[tcp[c]]);
      }
    }
    out.push_back(box);
  }
  return out;
}

}  // namespace ctamp
