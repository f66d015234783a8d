#pragma once
// Messages to stderr that never stop the program: a closed terminal or a pipe whose reader has
// gone (EPIPE, with SIGPIPE ignored) drops the text instead of throwing as fmt::print would.
#include <cstdio>
#include <fmt/format.h>
#include <string>
#include <utility>

namespace shearjam_cli {

template <class... Args> void say(fmt::format_string<Args...> f, Args&&... args) {
  const std::string s = fmt::format(f, std::forward<Args>(args)...);
  std::fputs(s.c_str(), stderr);
  std::fflush(stderr);
  std::clearerr(stderr);
}

} // namespace shearjam_cli
