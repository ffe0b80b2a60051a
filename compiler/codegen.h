#pragma once
// Generated code for the RHS: the lowered program of a CompiledModel (docs/equation-generation.md,
// "Generated code") written as C that reads its coefficients from an array the model passes in, so
// the source depends on the structure only; compiled by the system C compiler into a shared object,
// cached on disk by a hash of the source, the compiler and the flags, and loaded with dlopen once
// per process (every run and sweep point of one structure shares it). Nonlinear ops (laws, sources, modulated ratios)
// stay calls back into the law objects. Anything that goes wrong (no compiler, compile error, unusable cache) leaves
// the model on the interpreter and says why in one line; it never fails a run.
#include <memory>
#include <string>
#include <vector>

#include "compiler/compiled_model.h"

namespace drillbond {

struct CodegenOptions {
  // C compiler: a name looked up in PATH or a path. Empty: $DRILLBOND_CODEGEN_CC, else cc, gcc, clang.
  std::string compiler;
  // Cache folder. Empty: $DRILLBOND_CODEGEN_CACHE, else $XDG_CACHE_HOME/drillbond, else ~/.cache/drillbond.
  // One that cannot be created or written is replaced by codegen_temp_cache_dir() (with a note).
  std::string cache_dir;
  // A compile that takes longer is killed and the run uses the interpreter.
  double compile_timeout = 120.0;
};

// Flags the generated source is compiled with (part of the cache key). -ffp-contract=off keeps the
// products and sums rounded one by one, as in the interpreter, also on targets with FMA.
const std::vector<std::string>& codegen_flags();

// Models whose lowered program has more terms than this stay on the interpreter: the C compiler's
// time grows faster than the program (a 2000-state chain has 6000 terms).
constexpr std::size_t kCodegenMaxTerms = 200000;

// A compiled RHS loaded from the cache. Immutable and shared by every run (and thread) of the same
// source: the scratch it writes is the run's own vars, the coefficients it reads the run's own.
class GeneratedRhs {
 public:
  GeneratedRhs(void* handle, GeneratedRhsFn fn, std::string path, std::string fingerprint)
      : handle_(handle), fn_(fn), path_(std::move(path)), fingerprint_(std::move(fingerprint)) {}
  ~GeneratedRhs();
  GeneratedRhs(const GeneratedRhs&) = delete;
  GeneratedRhs& operator=(const GeneratedRhs&) = delete;
  GeneratedRhsFn function() const { return fn_; }
  const std::string& library_path() const { return path_; }
  // The hash of the source it was compiled from (checked again on every reuse in the process).
  const std::string& fingerprint() const { return fingerprint_; }

 private:
  void* handle_;
  GeneratedRhsFn fn_;
  std::string path_;
  std::string fingerprint_;
};

struct CodegenResult {
  bool active = false;    // the model now runs the generated RHS
  bool compiled = false;  // this call ran the compiler (false: loaded from the cache or already loaded)
  std::string library;    // the shared object in the cache
  std::string note;       // one line when inactive (why) or when a cache entry was rebuilt
};

// Generates, compiles (or finds in the cache) and loads the RHS of `model`, then switches the model
// to it. Never throws for a missing compiler, a failed compile or a bad cache entry: the result says
// why and the model stays on the interpreter.
CodegenResult enable_codegen(CompiledModel& model, const CodegenOptions& options = {});

// The folder enable_codegen would use, after the environment is applied.
std::string codegen_cache_dir(const CodegenOptions& options = {});
// The fallback folder for an unusable cache folder: <temp>/drillbond-codegen-<uid>.
std::string codegen_temp_cache_dir();

// Compiler runs in this process (benchmarks and tests: one per structure).
std::size_t codegen_compiles();

// Unloads the generated objects no run uses any more (tests and benchmarks that need the next
// enable_codegen to read the cache folder, as a new process would). Loaded objects stay loaded
// otherwise, for the life of the process.
void codegen_release_unused();

// `drillbond codegen`: writes DIR/rhs.c (the source enable_codegen compiles, with a comment per line
// naming its slot and its coefficients' values), DIR/coefficients.csv (index and value of every c[j])
// and DIR/README.md (how it maps to `drillbond equations`). Returns the files written. Throws std::runtime_error on I/O
// errors.
std::vector<std::string> write_codegen_source(const CompiledModel& model, const std::string& dir);

}  // namespace drillbond
