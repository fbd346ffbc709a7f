// The runtime's command-line entry points (docs/CONTRACT.md, "CLI"): `maggi-gen simulate` and
// `maggi-gen work-precision`, `maggi-gen linearize` dispatch here with argv[0] = the subcommand name.
// Exit codes: 0 ok, 1 bad scene or model, 2 usage, 3 compiling the model failed, 4 integration failed.
#pragma once

namespace maggi::run {

int simulate_main(int argc, char** argv);
int work_precision_main(int argc, char** argv);
int linearize_main(int argc, char** argv);  // maggi-gen linearize SCENE.yaml (issue 12)

}  // namespace maggi::run
