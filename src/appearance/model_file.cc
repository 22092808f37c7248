// SPDX-License-Identifier: Apache-2.0
#include "appearance/model_file.h"

#include "obscura/core/error.h"

namespace obscura {

cv::FileStorage OpenVersionedModelFile(const std::filesystem::path& path, const std::string& where,
                                       const std::string& kind, const std::string& format_name,
                                       int format_version) {
  if (!std::filesystem::exists(path)) throw InputError(where + ": file not found");
  cv::FileStorage in;
  try {
    in.open(path.string(), cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw InputError(where + ": unreadable (" + e.msg + ")");
  }
  if (!in.isOpened()) throw InputError(where + ": unreadable");
  std::string format;
  int version = 0;
  in["format"] >> format;
  in["version"] >> version;
  if (format != format_name || version != format_version)
    throw InputError(where + ": not an Obscura " + kind + " (format '" + format + "', version " +
                     std::to_string(version) + "; expected '" + format_name + "' version " +
                     std::to_string(format_version) + ")");
  return in;
}

}  // namespace obscura
