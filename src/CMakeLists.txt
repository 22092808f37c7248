# One library per module (see docs/architecture.md). Each folder owns its CMakeLists.txt.
foreach(module core appearance volume occluder multiobject synth eval calibration report pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
