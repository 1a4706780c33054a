// The JSON Schemas of the derived channels (channels.hpp), internal to pursuit::view.
#pragma once

#include <string_view>

#include "pursuit/view/channels.hpp"

namespace pursuit::view {

std::string_view schemaNameOf(Derived derived);  // "foxglove.Grid", ...
std::string_view topicOf(Derived derived);       // "/viz/grid", ...
std::string_view jsonSchemaOf(Derived derived);  // the JSON Schema's text

}  // namespace pursuit::view
