#include "io/build_identity.hpp"

#include <algorithm>

#include "source_digest.hpp"  // generated: ROCKDEM_SOURCE_DIGEST

namespace rockdem {

namespace {
constexpr const char* kMadeBy = "# made by rockdem ";
}

const std::string& source_digest() {
  static const std::string digest = ROCKDEM_SOURCE_DIGEST;
  return digest;
}

const std::string& build_identity() {
  static const std::string id = std::string(ROCKDEM_VERSION) + ", sources " + source_digest();
  return id;
}

std::string made_by_line() {
  return kMadeBy + build_identity() + "\n";
}

std::string made_by(const std::string& config_text) {
  const std::string prefix = kMadeBy;
  for (std::size_t at = 0; at < config_text.size();) {
    const std::size_t end = std::min(config_text.find('\n', at), config_text.size());
    if (config_text.compare(at, prefix.size(), prefix) == 0)
      return config_text.substr(at + prefix.size(), end - at - prefix.size());
    at = end + 1;
  }
  return "";
}

}  // namespace rockdem
