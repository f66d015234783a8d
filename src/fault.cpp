#include "shearjam/fault.hpp"

#include <csignal>
#include <cstdlib>
#include <string>

namespace shearjam {

void fault_point(std::string_view name) {
  const char* spec = std::getenv("SHEARJAM_FAULT");
  if (!spec) return;
  const std::string s(spec);
  const auto colon = s.find(':');
  if (colon == std::string::npos || s.compare(0, colon, name) != 0) return;
  // The count of calls so far lives in the environment of this process, so the hook keeps no
  // state of its own: SHEARJAM_FAULT_SEEN_<NAME> counts the calls.
  const std::string seen_key = "SHEARJAM_FAULT_SEEN_" + std::string(name);
  const char* seen = std::getenv(seen_key.c_str());
  const long count = (seen ? std::atol(seen) : 0) + 1;
  if (count >= std::atol(s.c_str() + colon + 1)) std::raise(SIGKILL);
  setenv(seen_key.c_str(), std::to_string(count).c_str(), 1);
}

} // namespace shearjam
