// The derived channels' JSON Schemas (viz_schemas.hpp): foxglove.Grid, foxglove.SceneUpdate and
// foxglove.Log as foxglove's own schemas (foxglove-sdk, schemas/jsonschema) name and type their fields, for
// the fields viz.cpp writes (SceneUpdate's entities: cubes and texts in full, the other primitives as the
// empty arrays viz.cpp sends), and pursuit.Metrics, the Plot panel's numbers. Put together once from the
// shared parts (time, pose, color), then constant.
#include "viz_schemas.hpp"

#include <string>

namespace pursuit::view {

namespace {

constexpr std::string_view kTopics[kDerivedCount] = {"/viz/grid", "/viz/scene", "/viz/events",
                                                     "/viz/metrics"};
constexpr std::string_view kNames[kDerivedCount] = {"foxglove.Grid", "foxglove.SceneUpdate", "foxglove.Log",
                                                    "pursuit.Metrics"};

std::string str(std::string_view text) { return std::string(text); }

std::string time(std::string_view title, std::string_view description) {
  return R"({"type":"object","title":")" + str(title) +
         R"(","properties":{"sec":{"type":"integer","minimum":0},"nsec":{"type":"integer","minimum":0,)"
         R"("maximum":999999999}},"description":")" +
         str(description) + R"("})";
}

std::string numbers(std::string_view title, std::string_view description, std::string_view names) {
  std::string properties, required;
  for (char name : names) {
    if (!properties.empty()) properties += ',';
    if (!required.empty()) required += ',';
    properties.append("\"").append(1, name).append(R"(":{"type":"number"})");
    required.append("\"").append(1, name).append("\"");
  }
  return R"({"title":")" + str(title) + R"(","description":")" + str(description) +
         R"(","type":"object","properties":{)" + properties + R"(},"required":[)" + required + "]}";
}

std::string pose(std::string_view description) {
  return R"({"title":"foxglove.Pose","description":")" + str(description) +
         R"(","type":"object","properties":{"position":)" +
         numbers("foxglove.Vector3", "Point denoting position in 3D space", "xyz") + R"(,"orientation":)" +
         numbers("foxglove.Quaternion", "Quaternion denoting orientation in 3D space", "xyzw") +
         R"(},"required":["position","orientation"]})";
}

std::string color(std::string_view description) { return numbers("foxglove.Color", description, "rgba"); }

std::string gridSchema() {
  return R"({"title":"foxglove.Grid","description":"A 2D grid of data","type":"object","properties":{)"
         R"("timestamp":)" +
         time("time", "Timestamp of grid") +
         R"(,"frame_id":{"type":"string","description":"Frame of reference"},)"
         R"("pose":)" +
         pose("Origin of grid's corner relative to frame of reference") +
         R"(,"column_count":{"type":"integer","minimum":0,"description":"Number of grid columns"},)"
         R"("cell_size":)" +
         numbers("foxglove.Vector2", "Size of single grid cell along x and y axes", "xy") +
         R"(,"row_stride":{"type":"integer","minimum":0,"description":"Number of bytes between rows in data"},)"
         R"("cell_stride":{"type":"integer","minimum":0,"description":"Number of bytes between cells in data"},)"
         R"("fields":{"type":"array","description":"Fields in data","items":{)"
         R"("title":"foxglove.PackedElementField","type":"object","properties":{)"
         R"("name":{"type":"string"},"offset":{"type":"integer","minimum":0},)"
         R"("type":{"title":"foxglove.NumericType","oneOf":[{"title":"UNKNOWN","const":0},)"
         R"({"title":"UINT8","const":1},{"title":"INT8","const":2},{"title":"UINT16","const":3},)"
         R"({"title":"INT16","const":4},{"title":"UINT32","const":5},{"title":"INT32","const":6},)"
         R"({"title":"FLOAT32","const":7},{"title":"FLOAT64","const":8}]}}}},)"
         R"("data":{"type":"string","contentEncoding":"base64","description":)"
         R"("Grid cell data in row-major order: 0 free, 1 obstacle, 2 evader, 3 pursuer in a group, 4 spare pursuer"}},)"
         R"("required":["timestamp","frame_id","pose","column_count","cell_size","row_stride","cell_stride",)"
         R"("fields","data"]})";
}

std::string cube() {
  return R"({"title":"foxglove.CubePrimitive","type":"object","properties":{"pose":)" +
         pose("Position of the center of the cube and orientation of the cube") + R"(,"size":)" +
         numbers("foxglove.Vector3", "Size of the cube along each axis", "xyz") + R"(,"color":)" +
         color("Color of the cube") + R"(},"required":["pose","size","color"]})";
}

std::string text() {
  return R"({"title":"foxglove.TextPrimitive","type":"object","properties":{"pose":)" +
         pose("Position of the center of the text box and orientation of the text") +
         R"(,"billboard":{"type":"boolean"},"font_size":{"type":"number"},"scale_invariant":{"type":"boolean"},)"
         R"("color":)" +
         color("Color of the text") +
         R"(,"text":{"type":"string"}},"required":["pose","billboard","font_size","scale_invariant","color","text"]})";
}

std::string entity() {
  std::string others;
  for (const char* name : {"arrows", "spheres", "cylinders", "lines", "triangles", "models"})
    others += std::string(",\"") + name + R"(":{"type":"array","items":{"type":"object"}})";
  return R"({"title":"foxglove.SceneEntity","type":"object","properties":{"timestamp":)" +
         time("time", "Timestamp of the entity") +
         R"(,"frame_id":{"type":"string"},"id":{"type":"string"},"lifetime":)" +
         time("duration", "Length of time after which the entity is removed; zero: until replaced") +
         R"(,"frame_locked":{"type":"boolean"},"metadata":{"type":"array","items":{"title":"foxglove.KeyValuePair",)"
         R"("type":"object","properties":{"key":{"type":"string"},"value":{"type":"string"}},)"
         R"("required":["key","value"]}},"cubes":{"type":"array","items":)" +
         cube() + R"(},"texts":{"type":"array","items":)" + text() + "}" + others +
         R"(},"required":["timestamp","frame_id","id","lifetime","frame_locked","metadata","cubes","texts"]})";
}

std::string sceneSchema() {
  return R"({"title":"foxglove.SceneUpdate","description":"An update to the entities displayed in a 3D scene",)"
         R"("type":"object","properties":{"deletions":{"type":"array","items":{)"
         R"("title":"foxglove.SceneEntityDeletion","type":"object","properties":{"timestamp":)" +
         time("time", "Timestamp of the deletion") +
         R"(,"type":{"title":"foxglove.SceneEntityDeletionType","oneOf":[{"title":"MATCHING_ID","const":0},)"
         R"({"title":"ALL","const":1}]},"id":{"type":"string"}},"required":["timestamp","type","id"]}},)"
         R"("entities":{"type":"array","items":)" +
         entity() + R"(}},"required":["deletions","entities"]})";
}

std::string logSchema() {
  return R"({"title":"foxglove.Log","description":"A log message","type":"object","properties":{"timestamp":)" +
         time("time", "Timestamp of log message") +
         R"(,"level":{"title":"foxglove.LogLevel","oneOf":[{"title":"UNKNOWN","const":0},{"title":"DEBUG","const":1},)"
         R"({"title":"INFO","const":2},{"title":"WARNING","const":3},{"title":"ERROR","const":4},)"
         R"({"title":"FATAL","const":5}]},"message":{"type":"string"},"name":{"type":"string"},)"
         R"("file":{"type":"string"},"line":{"type":"integer","minimum":0}},)"
         R"("required":["timestamp","level","message","name","file","line"]})";
}

std::string metricsSchema() {
  const auto count = [](const char* description) {
    return std::string(R"({"type":"integer","minimum":0,"description":")") + description + "\"}";
  };
  return R"({"title":"pursuit.Metrics","description":"The run's numbers at one world state, as the view saw them",)"
         R"("type":"object","properties":{"episode":)" +
         count("Episode") + R"(,"tick":)" + count("Tick of the episode") + R"(,"task_epoch":)" +
         count("Task epoch") +
         R"(,"omega":{"type":"number","description":"Mean omega the intents of the previous tick reported"},)"
         R"("tsd":{"type":"number","description":"TSD of the epoch's highest committed round"},"rounds":)" +
         count("Agreement rounds of the epoch (highest committed round + 1)") + R"(,"deliveries":)" +
         count("Coalition samples the committers read until they decided") +
         R"(,"agreement_latency_ms":{"type":["number","null"],"description":)"
         R"("The epoch's start to its last commit seen, on this viewer's clock; null until decided"},"agents":)" +
         count("Agents on the grid") + R"(,"captured":)" + count("Captures of the episode so far") +
         R"(},"required":["episode","tick","task_epoch","omega","tsd","rounds","deliveries",)"
         R"("agreement_latency_ms","agents","captured"]})";
}

}  // namespace

std::string_view schemaNameOf(Derived derived) { return kNames[static_cast<int>(derived)]; }
std::string_view topicOf(Derived derived) { return kTopics[static_cast<int>(derived)]; }

std::string_view jsonSchemaOf(Derived derived) {
  static const std::string schemas[kDerivedCount] = {gridSchema(), sceneSchema(), logSchema(),
                                                     metricsSchema()};
  return schemas[static_cast<int>(derived)];
}

}  // namespace pursuit::view
