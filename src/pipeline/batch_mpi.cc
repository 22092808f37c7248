// SPDX-License-Identifier: Apache-2.0
/// @file batch_mpi.cc
/// @brief RunDistributedBatch with MPI (batch_distributed.h, docs/cluster.md): per-rank chunk jobs,
///        the sparse reduction of the occluder evidence onto rank 0, one rank's failure fails all.
#include <mpi.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

#include "obscura/core/atomic_file.h"
#include "obscura/core/error.h"
#include "obscura/occluder/occluder_export.h"
#include "obscura/occluder/occluder_map.h"
#include "obscura/pipeline/batch_distributed.h"
#include "obscura/pipeline/frame_selection.h"

namespace obscura {
namespace fs = std::filesystem;
namespace {

constexpr int kMessageBytes = 1024;  // one rank's error message in the failure gather

/// MPI_Init_thread / MPI_Finalize (the frame loop's TBB threads never call MPI: FUNNELED).
struct MpiSession {
  MpiSession() {
    int initialized = 0;
    MPI_Initialized(&initialized);
    if (!initialized) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      owner = true;
    }
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
  }
  ~MpiSession() {
    if (owner) MPI_Finalize();
  }
  bool owner = false;
  int rank = 0;
  int size = 1;
};

/// A rank's outcome: 0 ok, else the exit code of its error (1 other, 2 usage, 3 input).
struct RankStatus {
  int code = 0;
  std::string message;
};

template <typename F>
RankStatus Try(F&& f) {
  try {
    f();
    return {};
  } catch (const UsageError& e) {
    return {2, e.what()};
  } catch (const InputError& e) {
    return {3, e.what()};
  } catch (const std::exception& e) {
    return {1, e.what()};
  }
}

/// Every rank learns every rank's status; the first failing rank's error is thrown on all ranks
/// (rank 0 with its message; the others briefly), so the whole job fails with one clear message.
void FailIfAnyRankFailed(const MpiSession& mpi, const RankStatus& mine, const std::string& what,
                         const std::vector<FrameRange>& chunks) {
  std::vector<int> codes(mpi.size);
  MPI_Allgather(&mine.code, 1, MPI_INT, codes.data(), 1, MPI_INT, MPI_COMM_WORLD);
  char buf[kMessageBytes] = {};
  std::strncpy(buf, mine.message.c_str(), kMessageBytes - 1);
  std::vector<char> all(static_cast<size_t>(kMessageBytes) * mpi.size);
  MPI_Allgather(buf, kMessageBytes, MPI_CHAR, all.data(), kMessageBytes, MPI_CHAR, MPI_COMM_WORLD);
  for (int r = 0; r < mpi.size; ++r) {
    if (codes[r] == 0) continue;
    const std::string frames = chunks.empty() ? std::string()
                                              : " (frames " + std::to_string(chunks[r].first) + ".." +
                                                    std::to_string(chunks[r].last) + ")";
    const std::string msg = "batch: rank " + std::to_string(r) + " of " + std::to_string(mpi.size) + frames +
                            " failed " + what + ": " + std::string(&all[static_cast<size_t>(r) * kMessageBytes]) +
                            (mpi.rank == 0 ? "; the job failed (rerun the same command to resume each rank's chunk)"
                                           : "");
    if (codes[r] == 2) throw UsageError(msg);
    if (codes[r] == 3) throw InputError(msg);
    throw std::runtime_error(msg);
  }
}

std::string ReadBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot read the rank's occluder map");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Gathers every rank's `bytes` on rank 0 (in rank order).
std::vector<std::string> GatherBytes(const MpiSession& mpi, const std::string& bytes) {
  const long long mine = static_cast<long long>(bytes.size());
  std::vector<long long> sizes(mpi.size);
  MPI_Gather(&mine, 1, MPI_LONG_LONG, sizes.data(), 1, MPI_LONG_LONG, 0, MPI_COMM_WORLD);
  std::vector<int> counts(mpi.size), displs(mpi.size);
  long long total = 0;
  for (int r = 0; r < mpi.size; ++r) {
    counts[r] = static_cast<int>(sizes[r]);
    displs[r] = static_cast<int>(total);
    total += sizes[r];
  }
  std::string all(mpi.rank == 0 ? static_cast<size_t>(total) : 0, '\0');
  MPI_Gatherv(bytes.data(), static_cast<int>(mine), MPI_CHAR, all.data(), counts.data(), displs.data(), MPI_CHAR, 0,
              MPI_COMM_WORLD);
  std::vector<std::string> out;
  if (mpi.rank == 0)
    for (int r = 0; r < mpi.size; ++r) out.push_back(all.substr(displs[r], counts[r]));
  return out;
}

/// Rank 0: the maps of the chunks merged in rank order (OccluderMap::Merge, as `occluder merge`),
/// written as <out>/occluder/occluder.{ot,bt,vdb}.
void MergeOccluderMaps(const std::vector<std::string>& maps, const ReconstructOptions& options) {
  std::optional<OccluderMap> merged;
  const fs::path scratch = options.out_dir / "ranks";
  for (size_t r = 0; r < maps.size(); ++r) {
    if (maps[r].empty()) continue;  // a rank without frames
    const fs::path tmp = scratch / (".merge." + std::to_string(::getpid()) + "." + std::to_string(r) + ".ot");
    { std::ofstream(tmp, std::ios::binary) << maps[r]; }
    OccluderMap map = OccluderMap::Load(tmp);
    fs::remove(tmp);
    if (!merged) merged.emplace(std::move(map));
    else merged->Merge(map);
  }
  if (!merged) return;
  const fs::path dir = options.out_dir / "occluder";
  OccluderExportOptions exports;
  exports.thresholds = options.occluder.thresholds;
  merged->Save(dir / "occluder.ot");
  ExportOccluderBt(*merged, dir / "occluder.bt", exports);
  ExportOccluderVdb(*merged, dir / "occluder.vdb", exports);
}

void RefuseUnsupported(const ReconstructOptions& o, int ranks) {
  const std::string k = " with " + std::to_string(ranks) + " MPI ranks";
  if (o.multi_object.enabled)
    throw UsageError("batch --multi-object" + k +
                     ": identity stitching across chunks is not implemented (docs/cluster.md); run with one rank");
  if (o.occluder.enabled && o.occluder.use_prior)
    throw UsageError("batch --occluder-prior" + k +
                     ": the two-pass run (occluder pass, then the dynamic pass with the final map) is not "
                     "implemented (docs/cluster.md); run with one rank");
  if (!o.occluder.continue_from.empty())
    throw UsageError("batch --occluder-map" + k + ": every rank would add the same map; merge it afterwards "
                     "with `obscura occluder merge`");
}

/// Rank r's job folder; its frames/ links to <out>/frames.
fs::path PrepareRankFolder(const fs::path& out, int rank, int ranks) {
  const fs::path dir = out / "ranks" / ("rank_" + std::to_string(rank) + "_of_" + std::to_string(ranks));
  fs::create_directories(dir);
  fs::create_directories(out / "frames");
  const fs::path link = dir / "frames";
  if (!fs::is_symlink(link)) fs::create_directory_symlink(fs::path("..") / ".." / "frames", link);
  return dir;
}

}  // namespace

BatchSummary RunDistributedBatch(const Scene& scene, const ReconstructOptions& options,
                                 const std::string& command_line) {
  MpiSession mpi;
  if (mpi.size == 1) return RunBatch(scene, options, command_line);
  RefuseUnsupported(options, mpi.size);
  const FrameRange all = options.frames.value_or(scene.frame_range);
  ValidateFrameRange(scene, all);
  std::vector<FrameRange> chunks;
  for (int r = 0; r < mpi.size; ++r) chunks.push_back(RankFrames(all, r, mpi.size));

  // The job: rank 0 checks <out>/batch.json (a changed option is refused before any rank starts).
  BatchSummary summary;
  summary.batch_json = options.out_dir / "batch.json";
  nlohmann::json parameters = BatchParameters(scene, options);
  parameters["mpi_ranks"] = mpi.size;
  int completed = 0;
  RankStatus job = Try([&] {
    if (mpi.rank == 0) completed = OpenBatchJob(summary.batch_json, parameters, command_line);
  });
  FailIfAnyRankFailed(mpi, job, "to open the job", {});
  MPI_Bcast(&completed, 1, MPI_INT, 0, MPI_COMM_WORLD);
  if (completed) {
    summary.already_complete = true;
    return summary;
  }

  // Each rank's chunk, as a restartable job of its own.
  const FrameRange mine = chunks[mpi.rank];
  std::string map_bytes;
  double seconds = 0, per_frame_median_s = 0;
  RankStatus status = Try([&] {
    if (mine.Count() == 0) return;
    ReconstructOptions o = options;
    o.out_dir = PrepareRankFolder(options.out_dir, mpi.rank, mpi.size);
    o.frames = mine;
    spdlog::info("batch: rank {} of {}: frames {}..{} in {}", mpi.rank, mpi.size, mine.first, mine.last,
                 o.out_dir.string());
    BatchSummary s = RunBatch(scene, o, command_line);
    seconds = s.reconstruct.total_s;
    per_frame_median_s = s.reconstruct.per_frame_median_s;
    summary.resumed_after_frame = s.resumed_after_frame;
    summary.reconstruct = std::move(s.reconstruct);
    if (o.occluder.enabled) map_bytes = ReadBytes(o.out_dir / "occluder" / "occluder.ot");
  });
  FailIfAnyRankFailed(mpi, status, "", chunks);

  // The sparse reduction of the occluder evidence onto rank 0.
  const std::vector<std::string> maps = GatherBytes(mpi, map_bytes);
  std::vector<double> rank_seconds(mpi.size), rank_median(mpi.size);
  MPI_Gather(&seconds, 1, MPI_DOUBLE, rank_seconds.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  MPI_Gather(&per_frame_median_s, 1, MPI_DOUBLE, rank_median.data(), 1, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  RankStatus merge = Try([&] {
    if (mpi.rank != 0) return;
    const double t0 = MPI_Wtime();
    if (options.occluder.enabled) MergeOccluderMaps(maps, options);
    nlohmann::json ranks = nlohmann::json::array();
    long long reduced = 0;
    for (int r = 0; r < mpi.size; ++r) {
      ranks.push_back({{"rank", r},
                       {"frames", {chunks[r].first, chunks[r].last}},
                       {"seconds", rank_seconds[r]},
                       {"per_frame_median_s", rank_median[r]},
                       {"occluder_map_bytes", maps[r].size()}});
      reduced += static_cast<long long>(maps[r].size());
    }
    const nlohmann::json extra = {
        {"mpi", {{"ranks", ranks}, {"reduced_bytes", reduced}, {"merge_s", MPI_Wtime() - t0}}}};
    CompleteBatchJob(summary.batch_json, parameters, command_line, extra);
    spdlog::info("batch: {} ranks done; occluder evidence reduced: {} bytes, merged in {:.2f} s", mpi.size,
                 reduced, MPI_Wtime() - t0);
  });
  FailIfAnyRankFailed(mpi, merge, "to merge the occluder maps", {});
  return summary;
}

}  // namespace obscura
