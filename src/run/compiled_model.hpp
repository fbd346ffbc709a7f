// An emitted header compiled into a shared object and loaded: a C-ABI shim wraps NAME::rhs etc.
// (through the *_from_array helpers) for double and long double; the object is cached under a
// hash of (emitted code + shim + compiler + flags) so an unchanged model is compiled once.
#pragma once
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace maggi::run {

// One kernel entry point: a plain function of the compiled object, or a function with a context
// (the tape evaluator of src/run/evaluator.hpp). Called as `k.rhs(t, x, p, u, out)`, tested as
// `if (k.rhs)` / `k.rhs != nullptr`, like the function pointer it replaces.
template <class Sig> class KernelFn;
template <class R, class... A> class KernelFn<R(A...)> {
 public:
  using Raw = R (*)(A...);
  using Bound = R (*)(const void*, A...);
  KernelFn() = default;
  KernelFn(std::nullptr_t) {}
  KernelFn(Raw f) : raw_(f) {}
  KernelFn(Bound f, const void* context) : bound_(f), context_(context) {}
  R operator()(A... a) const { return bound_ ? bound_(context_, a...) : raw_(a...); }
  explicit operator bool() const { return raw_ != nullptr || bound_ != nullptr; }
  friend bool operator==(const KernelFn& f, std::nullptr_t) { return !f; }
  friend bool operator!=(const KernelFn& f, std::nullptr_t) { return static_cast<bool>(f); }

 private:
  Raw raw_ = nullptr;
  Bound bound_ = nullptr;
  const void* context_ = nullptr;
};

// Kernel entry points of one scalar type S; p, u are arrays in parameter_names/input_names order.
template <class S> struct Kernels {
  using Vector = KernelFn<void(S t, const S* x, const S* p, const S* u, S* out)>;
  using Scalar = KernelFn<S(S t, const S* x, const S* p, const S* u)>;
  // reactions, kinetic_energy and constraint_residuals are nullptr when the header was
  // specialized to a scene that does not ask for them (outputs:)
  Vector rhs = nullptr;                   // xdot (n_state)
  Vector reactions = nullptr;             // lambda (n_constraints)
  Vector kinematics = nullptr;            // qdot (n_coordinates)
  Vector constraint_residuals = nullptr;  // a qdot + a_t (n_constraints)
  Vector jacobian = nullptr;              // d(xdot)/dx, row-major (n_state x n_state)
  // d(xdot)/du, row-major (n_state x n_inputs): the header's input_jacobian, else the shim's
  // central differences in the inputs (input_jacobian_kind says which)
  Vector input_jacobian = nullptr;
  Scalar kinetic_energy = nullptr;
  Scalar potential_energy = nullptr;  // 0 if the header has none
  // nullptr when the header lacks them:
  Vector position_residuals = nullptr;    // f_k(q,t) of the holonomic rows (n_holonomic)
  Vector constraint_matrix = nullptr;     // a^k_i(q,t), row-major (n_constraints x n_coordinates)
  Vector pivots = nullptr;                // the formulation's pivots (n_pivots)
};

struct CompiledModel {
  std::string name;  // the header's namespace
  int n_coordinates = 0, n_constraints = 0, n_speeds = 0, n_state = 0, n_parameters = 0,
      n_inputs = 0;
  std::vector<std::string> state_names, parameter_names, input_names, reaction_names;
  // "maggi", "hadamard" (x = [q, independent speeds]) or "null_space" (x = [q, q'])
  std::string formulation_kind;
  int n_holonomic = 0, n_pivots = 0;
  std::vector<int> holonomic_rows;        // constraint rows given at position level, f_k(q,t) = 0
  std::vector<std::string> pivot_names;   // where the formulation divides by a quantity that can vanish
  bool has_potential_energy = false;
  std::vector<double> default_parameters, default_inputs;  // the structs' member initializers
  // the header's jacobian_kind ("symbolic", "central-differences"; "analytic" if it does not
  // say), or the shim's central differences when the header has no jacobian
  std::string jacobian_kind;
  bool analytic_jacobian = false;  // a jacobian that is not a difference quotient
  std::string input_jacobian_kind;  // the header's input_jacobian_kind, or the shim's differences
  Kernels<double> f64;
  Kernels<long double> f80;
  std::string library_path;  // empty for the tape evaluator
  // "compiled" (the shared object's kernels) or "interpreted" (src/run/evaluator.hpp); a compiled
  // model built without some kernels (BuildOptions::jacobian, long_double) takes those from the
  // evaluator: kernel_sources says which.
  std::string backend = "compiled";
  std::string kernel_sources = "all kernels from the compiled object";
  std::shared_ptr<const void> keep_alive;  // what the kernels' contexts point to

  template <class S> const Kernels<S>& kernels() const {
    if constexpr (sizeof(S) == sizeof(double)) return f64;
    else return f80;
  }
  int index_of_state(const std::string& n) const;      // -1 if absent
  int index_of_parameter(const std::string& n) const;  // -1 if absent
  int index_of_input(const std::string& n) const;      // -1 if absent
};

struct BuildOptions {
  std::string cache_dir;               // MAGGI_CACHE_DIR, else $XDG_CACHE_HOME/maggi-gen, else ~/.cache/maggi-gen
  std::string compiler;                // MAGGI_CXX, else c++
  std::vector<std::string> flags;      // -std=c++20 -O2 -fPIC -shared -I/usr/include/eigen3
  // The kernel set of the object (part of the cache key): jacobian and input_jacobian, and the
  // long double kernels, only when asked for (the symbolic jacobian is most of the compile time;
  // long double doubles it). What is left out a session takes from the tape evaluator.
  bool jacobian = true;
  bool long_double = true;
  static BuildOptions defaults();
  std::string command_line() const;    // compiler and flags, for summaries
  std::string kernel_set() const;      // "f64 [+jacobian] [+f80]", for summaries and the key
};

struct BuildInfo {
  bool cache_hit = false;
  double seconds = 0;      // compile (0 on a hit) + load
  std::string directory;   // cache entry: model.hpp, shim.cpp, model.so, build.log
  std::string rebuilt;     // non-empty: the entry's object was damaged (why) and has been rebuilt
};

// The code a header compiles to, without its comments (file names of the model and the scene,
// the description): two scenes that differ only in what the code does not contain (initial
// state, inputs, t_end, tolerances, file names) have one identity and share one object.
std::string code_identity(const std::string& header_text);

// The cache entry (directory) of a header under options.
std::string cache_entry(const std::string& header_text, const std::string& name, const BuildOptions& options);

// The entry's object if it has one that loads (never compiles): nullptr and *damaged empty when
// there is none; nullptr and *damaged = why when there is one that does not load (truncated,
// garbage, another ABI), which is then removed so the next build replaces it.
std::shared_ptr<const CompiledModel> load_cached(const std::string& header_text, const std::string& name,
                                                 const BuildOptions& options, BuildInfo* info,
                                                 std::string* damaged);

// Write the entry's sources and compile them in a detached process (its own session, output to
// the entry's build.log), which fills the cache even when this process ends first. False with
// a reason when it cannot start.
bool start_background_build(const std::string& header_text, const std::string& name,
                            const BuildOptions& options, std::string* error);

// FNV-1a (64 bit): stable across builds and platforms, for cache keys.
std::uint64_t content_hash(std::string_view s, std::uint64_t seed = 1469598103934665603ULL);

// MAGGI_CACHE_DIR, else $XDG_CACHE_HOME/maggi-gen, else ~/.cache/maggi-gen.
std::string default_cache_dir();

// The C-ABI shim for a header whose namespace is `name` (it #includes "model.hpp").
std::string generate_shim(const std::string& name);

// Compile (or reuse) and dlopen. nullptr on failure with a message in *error (compiler output
// included). Loaded objects stay loaded for the life of the process. A cached object that does
// not load is rebuilt (BuildInfo::rebuilt says why).
std::shared_ptr<const CompiledModel> build_model(const std::string& header_text,
                                                 const std::string& name,
                                                 const BuildOptions& options, BuildInfo* info,
                                                 std::string* error);

}  // namespace maggi::run
