// The page `GET /` serves: view/web/index.html, built into the executable at build time (HTML, CSS and
// JavaScript in one file; nothing is fetched from elsewhere).
#pragma once

#include <string_view>

namespace pursuit::view {

std::string_view pageHtml();

}  // namespace pursuit::view
