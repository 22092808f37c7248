// SPDX-License-Identifier: Apache-2.0
/// @file test_kill_point.cc
/// @brief OBSCURA_TEST_KILL_AT (see test_kill_point.h).
#include "obscura/core/test_kill_point.h"

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <string>

namespace obscura {
namespace {

struct KillAt {
  std::string point;  // empty: no kill point set
  long n = 0;
};

KillAt ParseKillAt() {
  KillAt k;
  const char* env = std::getenv("OBSCURA_TEST_KILL_AT");
  if (!env) return k;
  const std::string s = env;
  const size_t colon = s.rfind(':');
  if (colon == std::string::npos || colon == 0) return k;
  k.n = std::strtol(s.c_str() + colon + 1, nullptr, 10);
  if (k.n >= 1) k.point = s.substr(0, colon);
  return k;
}

}  // namespace

void TestKillPoint(std::string_view point) {
  static const KillAt kill_at = ParseKillAt();
  static std::atomic<long> passes{0};
  if (kill_at.point.empty() || point != kill_at.point) return;
  if (++passes == kill_at.n) std::raise(SIGKILL);
}

}  // namespace obscura
