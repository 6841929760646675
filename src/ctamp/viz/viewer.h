#pragma once

// The self-contained HTML viewer of a solution (docs/viewer.md): the robot, the scene and the
// objects in 3-D (three.js, inlined), the plan animated along its paths, the sequence with the
// current action, optionally the TCP interval boxes of the initial filtering, and for a
// rejected sequence the culprit action with its object highlighted.
//
// The C++ side computes every pose (ReplaySolution, FclCollisionWorld::ShapePoses); the page
// only draws primitives at them. The data embedded in the page is documented in docs/viewer.md
// ("Data").

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ctamp/constraints/build_network.h"
#include "ctamp/filter/filter.h"
#include "ctamp/geometry/box.h"
#include "ctamp/kinmap/kinematic_bounds.h"
#include "ctamp/robot/robot_model.h"
#include "ctamp/scene/scene.h"
#include "ctamp/symbolic/sequence.h"
#include "ctamp/viz/replay.h"

namespace ctamp {

/// The TCP position box (x, y, z intervals) of one action after filtering.
struct TcpBox {
  int action = 0;  ///< 1-based
  Box3 box;
};

/// Options of the viewer. Aggregate with defaults; checked by Validate().
struct ViewerOptions {
  /// How the plan is animated.
  ReplayOptions replay;
  /// Page title and heading; empty: "<sequence> in <scene>" from the solution.
  std::string title;
  /// Positions and quaternion components in the page are rounded to this many decimals
  /// (5: 10 µm), in [3, 9]; keeps the page small.
  int decimals = 5;

  /// @throws InputError naming the field out of range.
  void Validate() const;
};

/// What the viewer shows. Pointers are borrowed; robot, scene and solution are required.
struct ViewerInputs {
  const RobotModel* robot = nullptr;
  const Scene* scene = nullptr;
  /// A solution document (SolutionToJson, `ctamp solve --out`).
  const nlohmann::json* solution = nullptr;
  /// The solution's file name, for messages.
  std::string solution_file = "solution";
  /// The sequence the solution instantiates: its lines are listed in the page, and for a
  /// rejected solution the culprit action's line and object come from it. May be null: then
  /// the lines are the solved steps' and a culprit is shown by number only.
  const Sequence* sequence = nullptr;
  /// Wire boxes to draw (FilteredTcpBoxes); empty: the toggle is disabled.
  std::vector<TcpBox> tcp_boxes;
  /// A sentence about the boxes, shown as the toggle's tooltip.
  std::string tcp_boxes_note;
};

/// What a viewer holds.
struct ViewerSummary {
  int frames = 0;
  int shapes = 0;
  int moving_shapes = 0;  ///< shapes whose pose changes during the animation
  int robot_shapes = 0;   ///< robot links and hands
  double duration_s = 0;
  std::size_t html_bytes = 0;
  std::string outcome;
  /// One line: frames, shapes, duration, size.
  std::string BriefReport() const;
};

/// The data the page draws (format "ctamp-viewer", docs/viewer.md): shapes with their owner,
/// type, size and a static pose or a track index; frames with a time, the current step and the
/// poses of the moving shapes; the steps, the sequence lines, the culprit, the TCP boxes, and
/// a camera that frames the scene.
/// @throws InputError as ReplaySolution, when the inputs or options are invalid, or when the
///         solution's culprit action is outside the sequence.
nlohmann::json ViewerData(const ViewerInputs& inputs, const ViewerOptions& options = {},
                          ViewerSummary* summary = nullptr);

/// The whole HTML page for `data`: styles, panel, the data as JSON and the bundled script
/// inlined, nothing loaded from elsewhere.
std::string ViewerHtml(const nlohmann::json& data);

/// ViewerData + ViewerHtml, written to `out` (through a temporary file renamed into place).
/// @throws InputError as ViewerData, or when `out` cannot be written.
ViewerSummary WriteViewer(const std::filesystem::path& out, const ViewerInputs& inputs,
                          const ViewerOptions& options = {});

/// The TCP boxes of the initial filtering (§VI-A, Alg. 3): BuildNetwork, InitialDomains,
/// FilterDomainList; per action with TCP variables, the (x, y, z) intervals, the union over
/// the domains kept. When the whole network is inconsistent and `culprit_action` > 1, the
/// boxes come from the consistent prefix of actions 1 .. culprit_action - 1 (BuildNetworkPrefix)
/// instead. `summary` (optional) receives the last filtering's summary.
/// @throws InputError as BuildNetwork and FilterDomainList.
std::vector<TcpBox> FilteredTcpBoxes(const Scene& scene, const Sequence& sequence,
                                     const KinematicBounds& bounds, int culprit_action = 0,
                                     const NetworkOptions& network_options = {},
                                     const FilterOptions& filter_options = {},
                                     FilterSummary* summary = nullptr);

}  // namespace ctamp
