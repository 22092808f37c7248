# SPDX-License-Identifier: Apache-2.0
obscura_add_test(synth/primitive SOURCES primitive_test.cc DEPS obscura_synth)
obscura_add_test(synth/walker SOURCES walker_test.cc DEPS obscura_synth)
obscura_add_test(synth/renderer SOURCES renderer_test.cc DEPS obscura_synth opencv_imgproc)
obscura_add_test(synth/gt_masks SOURCES gt_masks_test.cc DEPS obscura_synth opencv_imgcodecs)
obscura_add_test(synth/generator SOURCES generator_test.cc DEPS obscura_synth opencv_imgcodecs)
obscura_add_test(synth/randomize SOURCES randomize_test.cc DEPS obscura_synth opencv_imgcodecs)
