#pragma once
//! The replay page template: web/replay.html with its stylesheet and scripts inlined at build time
//! (cmake/AssembleReplay.cmake), embedded in the library. It holds the marker @CDPR_REPLAY_DATA@
//! exactly once, where replay_html() puts the run's data.
#include <string_view>

namespace cdpr::io {

std::string_view replay_template();

}  // namespace cdpr::io
