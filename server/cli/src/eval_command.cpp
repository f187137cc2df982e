// sphbim eval SCENE.json|-: every term and error of one scene, as one JSON object.

#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "io/scene_json.hpp"
#include "sphbim/evaluator.hpp"

namespace sphbim::cli {
namespace {

struct EvalOptions {
  std::string scene_path;
  Limits limits;
  int threads = 1;
};

int run_eval(const EvalOptions& options) {
  // 1. Parse and validate: every refusal happens here, before any work.
  const io::Json j = io::parse_json_text(read_input(options.scene_path));
  const Scene scene = io::scene_from_json(j, options.limits);
  // 2. Evaluate and print.
  EvaluatorOptions evaluator_options;
  evaluator_options.reuse_terms = false;
  evaluator_options.limits = options.limits;
  evaluator_options.threads = options.threads;
  const SceneResult result = Evaluator(evaluator_options).evaluate(scene);
  std::cout << io::result_to_json(scene, result).dump(2) << '\n';
  return kExitOk;
}

}  // namespace

Command add_eval_command(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* sub = app.add_subcommand("eval", "Evaluate one scene and print its result as JSON");
  sub->add_option("scene", options->scene_path, "Scene JSON file, or - for standard input")
      ->required();
  add_limit_options(*sub, options->limits);
  add_threads_option(*sub, options->threads,
                     "Threads of the evaluation: the realizations of a disordered sum and the "
                     "runs of a large ordered sum (the same bits for every count)");
  return {sub, [options] { return run_eval(*options); }};
}

}  // namespace sphbim::cli
