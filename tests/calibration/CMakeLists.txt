# SPDX-License-Identifier: Apache-2.0
# Calibration refinement: residuals and derivatives, refinement on analytic spheres, the CLI.
obscura_add_test(calibration/consistency_cost SOURCES consistency_cost_test.cc DEPS Obscura::calibration Obscura::synth)
obscura_add_test(calibration/refine_calibration SOURCES refine_calibration_test.cc DEPS Obscura::calibration Obscura::synth Obscura::eval)
obscura_add_test(calibration/calibration_score SOURCES calibration_score_test.cc DEPS Obscura::synth Obscura::eval)
