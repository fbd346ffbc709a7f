// The runtime's command-line entry points (docs/CONTRACT.md, "CLI"): `maggi-gen simulate` and
// `maggi-gen work-precision`, `maggi-gen linearize` dispatch here with argv[0] = the subcommand name.
// Exit codes: 0 ok, 1 bad scene or model, 2 usage, 3 compiling the model failed, 4 integration failed.
#pragma once

namespace maggi::run {

// The --help footer of both subcommands.
inline constexpr const char* kExitCodesHelp =
    "Exit codes: 0 success; 1 an error in the scene or the model (file:line:col: error: ..., with a hint);\n"
    "2 a usage error; 3 compiling the model failed; 4 the integration failed (simulate -o still writes the\n"
    "rows up to the failure).";

int simulate_main(int argc, char** argv);
int work_precision_main(int argc, char** argv);
int linearize_main(int argc, char** argv);  // maggi-gen linearize SCENE.yaml (issue 12)
int sweep_main(int argc, char** argv);      // maggi-gen sweep SCENE.yaml (issue 17)

}  // namespace maggi::run
