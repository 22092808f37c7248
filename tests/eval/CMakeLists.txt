# SPDX-License-Identifier: Apache-2.0
# Evaluation tests: label matching, lattices, revealed occluder, the evaluator, the CLI.
obscura_add_test(eval/label_matching SOURCES label_matching_test.cc DEPS Obscura::eval)
obscura_add_test(eval/lattice SOURCES lattice_test.cc DEPS Obscura::eval)
obscura_add_test(eval/revealed_occluder SOURCES revealed_occluder_test.cc DEPS Obscura::eval)
obscura_add_test(eval/evaluate SOURCES evaluate_test.cc DEPS Obscura::eval)
obscura_add_test(eval/eval_cli SOURCES eval_cli_test.cc DEPS Obscura::eval)
obscura_add_test(eval/occluder_concavity SOURCES occluder_concavity_test.cc DEPS Obscura::eval)
obscura_add_test(eval/discovery_score SOURCES discovery_score_test.cc DEPS Obscura::eval)
obscura_add_test(eval/occluded_recall SOURCES occluded_recall_test.cc DEPS Obscura::eval)
