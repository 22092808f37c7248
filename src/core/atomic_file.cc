// SPDX-License-Identifier: Apache-2.0
#include "obscura/core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <fstream>

#include "obscura/core/error.h"
#include "obscura/core/test_kill_point.h"

namespace obscura {
namespace fs = std::filesystem;

void WriteFileAtomically(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  static std::atomic<int> counter{0};
  if (path.has_parent_path()) fs::create_directories(path.parent_path());
  const fs::path tmp = path.parent_path() /
                       (".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++) + "." +
                        path.filename().string());
  try {
    write(tmp);
    if (!fs::exists(tmp)) throw std::runtime_error("writer produced no file for " + path.string());
    TestKillPoint("rename:" + path.filename().string());  // crash-safety tests only
    fs::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

void WriteTextFileAtomically(const fs::path& path, const std::string& contents) {
  WriteFileAtomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error("cannot open " + tmp.string() + " for writing");
    out << contents;
    out.close();
    if (!out) throw std::runtime_error("failed writing " + tmp.string());
  });
}

}  // namespace obscura
