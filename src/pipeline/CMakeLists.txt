# The reconstruction driver: frame loop stages, outputs, checkpoints (docs/reconstruct.md). It calls
# the report writer (src/report); nothing below it includes a pipeline header.
obscura_add_library(pipeline
  SOURCES
    batch.cc
    batch_split.cc
    checkpoint.cc
    checkpoint_file.cc
    frame_selection.cc
    multi_object_stage.cc
    occluder_stage.cc
    occluder_voxel_prior.cc
    options_fields.cc
    reconstruct.cc
    reconstruct_options.cc
    run_json.cc
    stage_infer.cc
    stage_likelihoods.cc
    stage_occluder.cc
    stage_prepare.cc
    stage_read.cc
    stage_report.cc
    stage_write.cc
    resource_budget.cc
    unoccluded_views.cc
    view_evidence.cc
  DEPS
    PUBLIC obscura_core obscura_appearance obscura_volume obscura_occluder obscura_multiobject obscura_report OpenVDB::openvdb TBB::tbb nlohmann_json::nlohmann_json
    PRIVATE spdlog::spdlog opencv_imgproc opencv_imgcodecs)
# `mpirun -np K obscura batch`: with MPI (OBSCURA_MPI), else a clear error (docs/cluster.md).
if(OBSCURA_MPI)
  target_sources(obscura_pipeline PRIVATE batch_mpi.cc)
  target_link_libraries(obscura_pipeline PRIVATE MPI::MPI_CXX)
else()
  target_sources(obscura_pipeline PRIVATE batch_mpi_off.cc)
endif()
