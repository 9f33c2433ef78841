// The replay page's template, web/replay.html, compiled in (page_template.cpp.in).
#pragma once

#include <string_view>

namespace ofnav::replay::detail {

/// The page, with the placeholder /*OFNAV_REPLAY_DATA*/ where the data goes.
std::string_view pageTemplate();

}  // namespace ofnav::replay::detail
