// SPDX-License-Identifier: Apache-2.0
#include "obscura/core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "obscura/core/error.h"
#include "obscura/core/test_kill_point.h"

namespace obscura {
namespace fs = std::filesystem;
namespace {

std::string Reason(int err) {
  std::string r = std::strerror(err);
  if (err == ENOSPC || err == EDQUOT) r += " (the disk is full)";
  if (err == EFBIG) r += " (a file size limit was reached)";
  return r;
}

[[noreturn]] void Fail(const fs::path& path, const std::string& what, int err) {
  throw OutputError(path.string() + ": " + what + ": " + Reason(err));
}

/// Fails if the device or the file size limit has no room left (the writer may have lost a write
/// it did not check), then fsyncs `tmp`.
void CheckAndSync(const fs::path& tmp, const fs::path& target) {
  const int fd = ::open(tmp.c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) Fail(target, "cannot reopen the temporary " + tmp.string(), errno);
  struct stat st {};
  int err = 0;
  if (::fstat(fd, &st) != 0) err = errno;
  // The probe byte: where the writer's last write hit ENOSPC / EFBIG, so does this one.
  const char probe = 0;
  if (!err && ::pwrite(fd, &probe, 1, st.st_size) != 1) err = errno ? errno : EIO;
  if (!err && ::ftruncate(fd, st.st_size) != 0) err = errno;
  if (!err && ::fsync(fd) != 0) err = errno;
  ::close(fd);
  if (err) Fail(target, "writing failed", err);
}

void SyncFolder(const fs::path& dir, const fs::path& target) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) Fail(target, "cannot open its folder for fsync", errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err != EINVAL) Fail(target, "fsync of its folder failed", err);  // EINVAL: not supported
}

}  // namespace

void WriteFileAtomically(const fs::path& path, const std::function<void(const fs::path&)>& write) {
  static std::atomic<int> counter{0};
  if (path.has_parent_path()) {
    std::error_code ec;
    fs::create_directories(path.parent_path(), ec);
    if (ec) Fail(path, "cannot create its folder", ec.value());
  }
  const fs::path tmp = path.parent_path() /
                       (".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++) + "." +
                        path.filename().string());
  try {
    errno = 0;
    try {
      write(tmp);
    } catch (const InputError&) {
      throw;
    } catch (const UsageError&) {
      throw;
    } catch (const OutputError&) {
      throw;
    } catch (const std::exception& e) {
      const int err = errno;
      throw OutputError(path.string() + ": writing failed: " + e.what() +
                        (err ? " (" + Reason(err) + ")" : std::string()));
    }
    if (!fs::exists(tmp)) throw OutputError(path.string() + ": the writer produced no file");
    CheckAndSync(tmp, path);
    TestKillPoint("rename:" + path.filename().string());  // crash-safety tests only
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) Fail(path, "cannot rename the temporary " + tmp.string() + " over it", ec.value());
    SyncFolder(path.parent_path(), path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

void WriteStreamAtomically(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  WriteFileAtomically(path, [&](const fs::path& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) Fail(path, "cannot create the temporary " + tmp.string(), errno);
    write(out);
    out.flush();
    if (!out) Fail(path, "writing failed", errno ? errno : EIO);
    out.close();
    if (!out) Fail(path, "closing failed", errno ? errno : EIO);
  });
}

void WriteTextFileAtomically(const fs::path& path, const std::string& contents) {
  WriteStreamAtomically(path, [&](std::ostream& out) { out.write(contents.data(), static_cast<std::streamsize>(contents.size())); });
}

void WriteImageAtomically(const fs::path& path, const cv::Mat& image, const std::vector<int>& params) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(path.extension().string(), image, bytes, params))
    throw OutputError(path.string() + ": cannot encode the image as " + path.extension().string());
  WriteStreamAtomically(path, [&](std::ostream& out) {
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  });
}

}  // namespace obscura
