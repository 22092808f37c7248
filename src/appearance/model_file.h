// SPDX-License-Identifier: Apache-2.0
/// @file model_file.h
/// @brief Opening the versioned OpenCV FileStorage files that hold saved appearance models.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

namespace obscura {

/// Opens `path` for reading and checks its `format` / `version` header. `where` names the model in
/// errors (e.g. "background model /x/cam00.yml"), `kind` is the model kind for the format message.
/// Throws InputError if the file is missing, unreadable or of another format or version.
cv::FileStorage OpenVersionedModelFile(const std::filesystem::path& path, const std::string& where,
                                       const std::string& kind, const std::string& format_name,
                                       int format_version);

}  // namespace obscura
