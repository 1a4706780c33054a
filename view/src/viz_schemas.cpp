// The derived channels' JSON Schemas (viz_schemas.hpp). Placeholder: the real schemas follow.
#include "viz_schemas.hpp"

namespace pursuit::view {

namespace {
constexpr std::string_view kTopics[kDerivedCount] = {"/viz/grid", "/viz/scene", "/viz/events",
                                                     "/viz/metrics"};
constexpr std::string_view kNames[kDerivedCount] = {"foxglove.Grid", "foxglove.SceneUpdate", "foxglove.Log",
                                                    "pursuit.Metrics"};
}  // namespace

std::string_view schemaNameOf(Derived derived) { return kNames[static_cast<int>(derived)]; }
std::string_view topicOf(Derived derived) { return kTopics[static_cast<int>(derived)]; }
std::string_view jsonSchemaOf(Derived) { return R"({"type":"object"})"; }

}  // namespace pursuit::view
