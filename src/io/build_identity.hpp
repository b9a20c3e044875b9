// Which rockdem made a result: its version and a digest of the code of the
// sources that compute results (src/ and app/ without their comments and
// layout, taken at build time by cmake/source_digest.cmake and .py). A
// change of the law, the loading or the analysis changes what a config
// gives without changing the config, so a finished run is reused (validate,
// study, envelope, calibrate) and a checkpoint continued only by the build
// that made it.
#pragma once

#include <string>

namespace rockdem {

// "0.1.0, sources 1f3a5c7e9b2d"
const std::string& build_identity();
// The digest alone: "1f3a5c7e9b2d".
const std::string& source_digest();

// The line a run's config.toml carries below its header:
// "# made by rockdem 0.1.0, sources 1f3a5c7e9b2d\n".
std::string made_by_line();

// The build a config.toml names on its made-by line ("" when it has none:
// written before rockdem recorded it).
std::string made_by(const std::string& config_text);

}  // namespace rockdem
