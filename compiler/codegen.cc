#include "compiler/codegen.h"

#include <dlfcn.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

extern char** environ;

namespace drillbond {

namespace fs = std::filesystem;

// Bump when the generated function's signature or the meaning of its arguments changes.
constexpr const char* kCodegenAbi = "drillbond-rhs-2";

namespace {

std::uint64_t codegen_fnv1a(const char* data, std::size_t n, std::uint64_t h = 1469598103934665603ull) {
  for (std::size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

std::string codegen_hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// A double as a C literal that reads back to the same value (17 significant digits round-trip).
std::string codegen_literal(double c) {
  if (std::isnan(c)) return "(__builtin_nan(\"\"))";
  if (std::isinf(c)) return c > 0 ? "(__builtin_inf())" : "(-__builtin_inf())";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", c);
  std::string s = buf;
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

// Text safe inside a C block comment.
std::string codegen_comment(std::string s) {
  for (std::size_t p; (p = s.find("*/")) != std::string::npos;) s.replace(p, 2, "* /");
  return s;
}

struct CodegenTerm {
  char src;  // 'x' or 'v'
  std::uint32_t idx;
  double coef;
};

// One assignment of the lowered program: dst[target] (= | +=) sum coef * src[idx].
struct CodegenRow {
  char dst;  // 'v' or 'd' (xdot)
  bool add;
  std::uint32_t target;
  std::vector<CodegenTerm> terms;
  std::string comment;
};

// Where the generated text goes: the code, its coefficient array c[] (in the order the code reads it)
// and, when annotated (`drillbond codegen`), a comment per line naming its slot and the values of its
// coefficients. Comments never reach the compiled source, so its hash depends on the structure only.
struct CodegenOut {
  std::ostream& body;
  std::vector<double>& coefs;
  bool annotate;
  void comment(const std::string& text) const {
    if (annotate) body << "  /* " << text << " */";
  }
};

std::string codegen_values(const std::vector<double>& coefs, std::size_t first, std::size_t count) {
  std::string s = "c[" + std::to_string(first) + "]";
  if (count > 1) s += "..c[" + std::to_string(first + count - 1) + "]";
  s += " =";
  for (std::size_t k = 0; k < count && k < 6; ++k) s += " " + codegen_literal(coefs[first + k]);
  if (count > 6) s += " ...";
  return s;
}

// +1 or -1 for a unit coefficient, 0 for any other. Unit coefficients are the junction structure's
// signs, not parameter values: they are written into the code (no load, no product), so they belong
// to the structure; a parameter that happens to be +-1 only costs one more compile.
int codegen_unit(double c) { return c == 1.0 ? 1 : c == -1.0 ? -1 : 0; }

// One term: +-src[index] for a unit coefficient, else `coef_ref`*src[index] (the value from c[]). a +
// (-1)*y is written a - y and (-1)*y as -y: the same values, since negation is exact.
void codegen_term(std::ostream& os, bool first, double coef, const std::string& coef_ref, char src,
                  const std::string& index) {
  const int unit = codegen_unit(coef);
  if (unit != 0) os << (first ? (unit < 0 ? "-" : "") : (unit < 0 ? " - " : " + ")) << src << "[" << index << "]";
  else os << (first ? "" : " + ") << coef_ref << "*" << src << "[" << index << "]";
}

// sum coef * src[idx] over a row's terms, left to right as the interpreter sums.
void codegen_sum(const CodegenOut& out, const std::vector<CodegenTerm>& terms) {
  if (terms.empty()) {
    out.body << "0.0";
    return;
  }
  for (std::size_t k = 0; k < terms.size(); ++k) {
    const double coef = terms[k].coef;
    codegen_term(out.body, k == 0, coef, "c[" + std::to_string(out.coefs.size()) + "]", terms[k].src,
                 std::to_string(terms[k].idx));
    if (codegen_unit(coef) == 0) out.coefs.push_back(coef);
  }
}

const char* codegen_dst(char dst) { return dst == 'd' ? "xdot" : "v"; }

// Rows r and r + 1 continue a run with these strides (target and every index step by a constant).
bool codegen_same_shape(const CodegenRow& a, const CodegenRow& b) {
  if (a.dst != b.dst || a.add != b.add || a.terms.size() != b.terms.size()) return false;
  for (std::size_t j = 0; j < a.terms.size(); ++j)
    if (a.terms[j].src != b.terms[j].src || codegen_unit(a.terms[j].coef) != codegen_unit(b.terms[j].coef))
      return false;
  return true;
}
std::vector<std::int64_t> codegen_strides(const CodegenRow& a, const CodegenRow& b) {
  std::vector<std::int64_t> d{static_cast<std::int64_t>(b.target) - a.target};
  for (std::size_t j = 0; j < a.terms.size(); ++j)
    d.push_back(static_cast<std::int64_t>(b.terms[j].idx) - a.terms[j].idx);
  return d;
}

std::string codegen_affine(std::int64_t base, std::int64_t stride) {
  if (stride == 0) return std::to_string(base);
  std::string s = std::to_string(base) + (stride < 0 ? " - " : " + ");
  const std::int64_t m = stride < 0 ? -stride : stride;
  return s + (m == 1 ? "i" : std::to_string(m) + "*i");
}

// Emits rows in order. A run of groups of P rows (P = 1..4: a chain's x' alternates p and q rows)
// in which group g + 1 is group g with every target and index moved by a constant becomes a loop
// of P statements (>= kCodegenMinLoop rows in all) reading its coefficients from c[] group by group:
// straight-line code for thousands of rows compiles slowly and runs out of the instruction cache.
// Rows keep their order and their sums. Only targets, indices and term counts decide the shape, never
// the coefficients' values, so every parameter value of a model gives the same source.
constexpr std::size_t kCodegenMinLoop = 8, kCodegenMaxPeriod = 4;

// Number of groups of `period` rows from r that shift by constant strides (1 if none).
std::size_t codegen_groups(const std::vector<CodegenRow>& rows, std::size_t r, std::size_t period,
                           std::vector<std::vector<std::int64_t>>& strides) {
  strides.assign(period, {});
  if (r + 2 * period > rows.size()) return 1;
  for (std::size_t q = 0; q < period; ++q) {
    if (rows[r + q].terms.empty() || !codegen_same_shape(rows[r + q], rows[r + period + q])) return 1;
    strides[q] = codegen_strides(rows[r + q], rows[r + period + q]);
  }
  std::size_t g = 2;
  for (; r + (g + 1) * period <= rows.size(); ++g) {
    bool ok = true;
    for (std::size_t q = 0; q < period && ok; ++q) {
      const auto& a = rows[r + (g - 1) * period + q];
      const auto& b = rows[r + g * period + q];
      ok = codegen_same_shape(a, b) && codegen_strides(a, b) == strides[q];
    }
    if (!ok) break;
  }
  return g;
}

void codegen_rows(const CodegenOut& out, const std::vector<CodegenRow>& rows) {
  std::vector<std::vector<std::int64_t>> strides, best_strides;
  for (std::size_t r = 0; r < rows.size();) {
    std::size_t period = 1, groups = 1;
    for (std::size_t p = 1; p <= kCodegenMaxPeriod; ++p) {
      const std::size_t g = codegen_groups(rows, r, p, strides);
      if (g >= 2 && g * p > groups * period) {
        period = p;
        groups = g;
        best_strides = strides;
      }
    }
    if (groups * period < kCodegenMinLoop || groups < 3) {
      const auto& row = rows[r++];
      const std::size_t first = out.coefs.size();
      out.body << "  " << codegen_dst(row.dst) << "[" << row.target << "] " << (row.add ? "+= " : "= ");
      codegen_sum(out, row.terms);
      out.body << ";";
      out.comment(row.comment +
                  (out.coefs.size() == first ? "" : ": " + codegen_values(out.coefs, first, out.coefs.size() - first)));
      out.body << "\n";
      continue;
    }
    const std::size_t e = r + groups * period;
    std::size_t width = 0;  // coefficients per group (unit ones are in the code)
    for (std::size_t q = 0; q < period; ++q)
      for (const auto& t : rows[r + q].terms) width += codegen_unit(t.coef) == 0;
    const std::size_t first = out.coefs.size();
    for (std::size_t k = r; k < e; ++k)
      for (const auto& t : rows[k].terms)
        if (codegen_unit(t.coef) == 0) out.coefs.push_back(t.coef);
    out.body << "  for (long i = 0; i < " << groups << "; ++i) {";
    out.comment(
        rows[r].comment + " .. " + rows[e - 1].comment +
        (width ? ": " + codegen_values(out.coefs, first, groups * width) + ", " + std::to_string(width) + " per pass"
               : ""));
    out.body << "\n";
    if (width) out.body << "    const double* restrict k = c + " << first << " + " << width << "*i;\n";
    std::size_t offset = 0;
    for (std::size_t q = 0; q < period; ++q) {
      const auto& row = rows[r + q];
      out.body << "    " << codegen_dst(row.dst) << "[" << codegen_affine(row.target, best_strides[q][0]) << "] "
               << (row.add ? "+= " : "= ");
      for (std::size_t j = 0; j < row.terms.size(); ++j) {
        const auto& t = row.terms[j];
        codegen_term(out.body, j == 0, t.coef, "k[" + std::to_string(offset) + "]", t.src,
                     codegen_affine(t.idx, best_strides[q][j + 1]));
        offset += codegen_unit(t.coef) == 0;
      }
      out.body << ";\n";
    }
    out.body << "  }\n";
    r = e;
  }
}

}  // namespace

CompiledProgram::GeneratedCode CompiledProgram::generated_code(bool annotate) const {
  GeneratedCode code;
  std::ostringstream body;
  const CodegenOut out{body, code.coefficients, annotate};
  body << "/* drillbond generated RHS (" << kCodegenAbi << "): " << n_states_
       << " states.\n"
          " * The lowered program of `drillbond equations` (docs/equation-generation.md, \"Generated code\"):\n"
          " *   v[k]     bond-variable slot k (named in the comments as in `drillbond equations`: e<n>, f<n>),\n"
          " *   x[i]     state i, xdot[i] its derivative,\n"
          " *   c[j]     coefficient j, passed in by the model (its values are in the comments of\n"
          " *            `drillbond codegen`; the compiled source has no comments, so one object serves\n"
          " *            every parameter value of one structure),\n"
          " *   op(...)  one nonlinear op (a law, a source, a modulated ratio) run by the law object itself.\n"
          " * Runs of rows of one shape are loops; each row sums its terms in the interpreter's order.\n"
          " * xdot == 0: fill only what the event functions read. Energy-audit quadratures stay in the host. */\n";
  body << "typedef void (*drillbond_op_fn)(void* run, unsigned op, double t, const double* x, double* v);\n\n";
  body << "void drillbond_rhs(double t, const double* restrict x, double* restrict xdot, double* restrict v,\n"
          "                  const double* restrict c, void* run, drillbond_op_fn op) {\n";
  std::vector<CodegenRow> rows;
  std::uint32_t r = 0;
  for (const LowStep& st : low_steps_) {
    rows.clear();
    for (; r < st.row_end; ++r) {
      const LowRow& row = low_rows_[r];
      CodegenRow cr{'v', false, row.target, {}, codegen_comment(slot_names_[row.target])};
      for (std::uint32_t k = row.begin; k < row.end; ++k)
        cr.terms.push_back({k < row.mid ? 'x' : 'v', low_idx_[k], low_coef_[k]});
      rows.push_back(std::move(cr));
    }
    codegen_rows(out, rows);
    if (st.op == kNoOp) continue;
    const Op& op = ops_[st.op];
    const auto& el = topology_.element(op.element);
    body << "  op(run, " << st.op << "u, t, x, v);";
    std::string what = kind_name(el.kind) + std::string(" '") + codegen_comment(el.id) + "'";
    if (op.kind == OpKind::LawN) {
      what += ":";
      for (std::uint32_t j = 0; j < op.arg_count; ++j)
        what += ' ' + codegen_comment(slot_names_[arg_slots_[op.arg_begin + op.arg_count + j]]);
    } else {
      what += ": " + codegen_comment(slot_names_[op.out]);
    }
    out.comment(what);
    body << "\n";
  }
  body << "  if (!xdot) return;\n";
  rows.clear();
  for (const XdotBlock& b : xd_blocks_) {
    for (std::size_t rr = 0; rr < b.rows; ++rr) {
      const auto target = static_cast<std::uint32_t>(b.contiguous ? b.target[0] + rr : b.target[rr]);
      std::size_t begin = 0, end = 0;
      if (b.width == 0) {
        begin = b.ptr[rr];
        end = b.ptr[rr + 1];
      } else {
        begin = rr * b.width;
        end = begin + b.width;
      }
      CodegenRow cr{
          'd', b.add, target, {}, "d" + codegen_comment(states_[target].name) + "/dt" + (b.add ? ", terms in v" : "")};
      for (std::size_t k = begin; k < end; ++k) cr.terms.push_back({b.from_v ? 'v' : 'x', b.idx[k], b.coef[k]});
      rows.push_back(std::move(cr));
    }
  }
  codegen_rows(out, rows);
  body << "}\n";
  code.source = body.str();
  return code;
}

void CompiledModel::use_generated_rhs(std::shared_ptr<const GeneratedRhs> rhs, std::vector<double> coefficients) {
  run_.generated_fn = rhs ? rhs->function() : nullptr;
  run_.generated = std::move(rhs);
  run_.generated_coefs = std::move(coefficients);
}

GeneratedRhs::~GeneratedRhs() {
  if (handle_) dlclose(handle_);
}

const std::vector<std::string>& codegen_flags() {
  static const std::vector<std::string> flags{"-O2", "-fPIC", "-shared", "-ffp-contract=off", "-std=c99"};
  return flags;
}

namespace {

std::string codegen_env(const char* name) {
  const char* v = std::getenv(name);
  return v ? v : "";
}

bool codegen_executable(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

// Absolute path of a compiler name or path; empty if there is none.
std::string codegen_resolve(const std::string& name) {
  if (name.find('/') != std::string::npos) return codegen_executable(name) ? name : "";
  std::istringstream path(codegen_env("PATH"));
  for (std::string dir; std::getline(path, dir, ':');) {
    const std::string p = (dir.empty() ? "." : dir) + "/" + name;
    if (codegen_executable(p)) return p;
  }
  return "";
}

// The compiler's identity for the cache key: its path and its file's size and time (an upgrade
// changes them) - cheaper than running `cc --version` for every model.
std::string codegen_compiler_identity(const std::string& path) {
  std::error_code ec;
  const auto real = fs::canonical(path, ec);
  struct stat st {};
  const std::string p = ec ? path : real.string();
  if (::stat(p.c_str(), &st) != 0) return p;
  return p + ":" + std::to_string(st.st_size) + ":" + std::to_string(st.st_mtime);
}

bool codegen_read_file(const std::string& path, std::string& out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return static_cast<bool>(in) || in.eof();
}

bool codegen_write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  out.close();
  return static_cast<bool>(out);
}

// "<size> <fnv1a>" of a file's bytes, the check a cached object must pass before dlopen sees it
// (a truncated ELF file can crash the loader instead of failing).
std::string codegen_checksum(const std::string& bytes) {
  return std::to_string(bytes.size()) + " " + codegen_hex(codegen_fnv1a(bytes.data(), bytes.size()));
}

std::string codegen_first_line(const std::string& path) {
  std::string text;
  if (!codegen_read_file(path, text)) return "";
  std::istringstream is(text);
  std::string line;
  while (std::getline(is, line))
    if (line.find("error") != std::string::npos) break;
  if (line.empty()) {
    is.clear();
    is.str(text);
    std::getline(is, line);
  }
  if (line.size() > 160) line = line.substr(0, 157) + "...";
  return line;
}

constexpr int kCodegenTimedOut = -2;

// Runs the compiler with its output in `log`; returns its exit status (-1: could not start,
// kCodegenTimedOut: killed after `timeout` seconds, so a stuck compiler cannot hang a run).
int codegen_run_compiler(const std::string& compiler, const std::string& src, const std::string& out,
                         const std::string& log, double timeout) {
  std::vector<std::string> args{compiler};
  for (const auto& f : codegen_flags()) args.push_back(f);
  args.insert(args.end(), {"-o", out, src});
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, compiler.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) return -1;
  int status = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) return -1;
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(pid, SIGKILL);
      while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      return kCodegenTimedOut;
    }
    ::usleep(2000);
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

// Loads a cached object after checking its checksum and the fingerprint of the source inside it.
std::shared_ptr<const GeneratedRhs> codegen_load(const std::string& so, const std::string& sum,
                                                 const std::string& fingerprint) {
  std::string bytes, expected;
  if (!codegen_read_file(so, bytes) || !codegen_read_file(sum, expected)) return nullptr;
  while (!expected.empty() && (expected.back() == '\n' || expected.back() == '\r')) expected.pop_back();
  if (expected != codegen_checksum(bytes)) return nullptr;
  void* h = dlopen(so.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) return nullptr;
  const auto* fp = static_cast<const char*>(dlsym(h, "drillbond_codegen_fingerprint"));
  void* fn = dlsym(h, "drillbond_rhs");
  if (!fp || !fn || fingerprint != fp) {
    dlclose(h);
    return nullptr;
  }
  GeneratedRhsFn rhs;
  static_assert(sizeof rhs == sizeof fn);
  std::memcpy(&rhs, &fn, sizeof rhs);  // object pointer -> function pointer, as POSIX dlsym allows
  return std::make_shared<const GeneratedRhs>(h, rhs, so, fingerprint);
}

std::mutex& codegen_mutex() {
  static std::mutex m;
  return m;
}
// Loaded objects by cache key, kept for the life of the process: every run of one structure (every
// point of a sweep) reuses the loaded object without reading the cache folder again.
std::map<std::string, std::shared_ptr<const GeneratedRhs>>& codegen_loaded() {
  static std::map<std::string, std::shared_ptr<const GeneratedRhs>> m;
  return m;
}
std::atomic<std::size_t> codegen_compiler_runs{0};
// Keys whose compile failed and compilers not found in this process: said once, not tried again (the
// cases of a run, the points of a sweep would each pay the failing compile and repeat its note).
std::set<std::string>& codegen_failed() {
  static std::set<std::string> s;
  return s;
}

// The fingerprint (a hash of the source body) is stored in the object and checked after dlopen.
std::string codegen_fingerprint(const std::string& body) {
  return codegen_hex(codegen_fnv1a(body.data(), body.size()));
}

std::string codegen_full_source(const std::string& body) {
  return body + "\nconst char drillbond_codegen_fingerprint[] = \"" + codegen_fingerprint(body) + "\";\n";
}

// A folder the cache can write to: created if missing; empty (and `why` says why) if not usable.
bool codegen_writable_dir(const std::string& dir, std::string& why) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    why = ec.message();
    return false;
  }
  if (::access(dir.c_str(), W_OK | X_OK) != 0) {
    why = std::strerror(errno);
    return false;
  }
  return true;
}

// An exclusive lock on one cache entry across processes (two `drillbond` runs of one structure at
// once, as ctest -j2 does): the second waits for the first's compile and then loads its object.
// Without a lock file (a read-only folder) the entry is still safe, only maybe compiled twice.
class CodegenEntryLock {
 public:
  explicit CodegenEntryLock(const std::string& path) : fd_(::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd_ >= 0)
      while (::flock(fd_, LOCK_EX) != 0 && errno == EINTR) {
      }
  }
  ~CodegenEntryLock() {
    if (fd_ >= 0) ::close(fd_);  // closing releases the lock
  }
  CodegenEntryLock(const CodegenEntryLock&) = delete;
  CodegenEntryLock& operator=(const CodegenEntryLock&) = delete;

 private:
  int fd_;
};

}  // namespace

std::size_t codegen_compiles() { return codegen_compiler_runs.load(); }

void codegen_release_unused() {
  std::lock_guard<std::mutex> lock(codegen_mutex());
  auto& loaded = codegen_loaded();
  for (auto it = loaded.begin(); it != loaded.end();) it = it->second.use_count() == 1 ? loaded.erase(it) : ++it;
}

std::string codegen_cache_dir(const CodegenOptions& options) {
  if (!options.cache_dir.empty()) return options.cache_dir;
  if (auto d = codegen_env("DRILLBOND_CODEGEN_CACHE"); !d.empty()) return d;
  if (auto d = codegen_env("XDG_CACHE_HOME"); !d.empty()) return d + "/drillbond";
  if (auto d = codegen_env("HOME"); !d.empty()) return d + "/.cache/drillbond";
  return codegen_temp_cache_dir();
}

std::string codegen_temp_cache_dir() {
  std::error_code ec;
  auto tmp = fs::temp_directory_path(ec);
  if (ec) tmp = "/tmp";
  return (tmp / ("drillbond-codegen-" + std::to_string(::getuid()))).string();
}

CodegenResult enable_codegen(CompiledModel& model, const CodegenOptions& options) {
  CodegenResult res;
  const std::size_t terms = model.lowered_term_count();
  if (terms > kCodegenMaxTerms) {
    res.note = "codegen: " + std::to_string(terms) + " terms in the lowered program (limit " +
               std::to_string(kCodegenMaxTerms) + "); running the interpreter";
    return res;
  }
  std::string wanted = options.compiler.empty() ? codegen_env("DRILLBOND_CODEGEN_CC") : options.compiler;
  std::string compiler;
  if (wanted.empty()) {
    for (const char* c : {"cc", "gcc", "clang"})
      if (!(compiler = codegen_resolve(c)).empty()) break;
    if (compiler.empty()) wanted = "cc";
  } else {
    compiler = codegen_resolve(wanted);
  }
  if (compiler.empty()) {
    std::lock_guard<std::mutex> lock(codegen_mutex());
    if (codegen_failed().insert("cc:" + wanted).second)
      res.note = "codegen: no C compiler '" + wanted + "' found; running the interpreter";
    return res;
  }
  // The key hashes everything the object depends on: the ABI, the compiler, its flags and the whole
  // compiled source (which has no coefficient values: they are the run's c[]).
  auto code = model.generated_code();
  const std::string body_fp = codegen_fingerprint(code.source), source = codegen_full_source(code.source);
  std::string key_text = std::string(kCodegenAbi) + "\n" + codegen_compiler_identity(compiler) + "\n";
  for (const auto& f : codegen_flags()) key_text += f + " ";
  key_text += "\n" + source;
  const std::string key = codegen_hex(codegen_fnv1a(key_text.data(), key_text.size()));

  std::lock_guard<std::mutex> lock(codegen_mutex());
  if (codegen_failed().count(key)) return res;
  auto& loaded = codegen_loaded();
  if (auto it = loaded.find(key); it != loaded.end() && it->second->fingerprint() == body_fp) {
    model.use_generated_rhs(it->second, std::move(code.coefficients));
    res.active = true;
    res.library = it->second->library_path();
    return res;
  }
  std::string dir = codegen_cache_dir(options), why, moved;
  if (!codegen_writable_dir(dir, why)) {
    const std::string tmp = codegen_temp_cache_dir();
    std::string tmp_why;
    if (tmp == dir || !codegen_writable_dir(tmp, tmp_why)) {
      res.note = "codegen: cannot use the cache folder " + dir + " (" + why + "); running the interpreter";
      return res;
    }
    moved = "the cache folder " + dir + " is not usable (" + why + "), used " + tmp + "; ";
    dir = tmp;
  }
  const std::string base = dir + "/rhs-" + key;
  const std::string so = base + ".so", sum = base + ".sum";
  res.library = so;
  const CodegenEntryLock entry_lock(base + ".lock");
  std::error_code ec;
  const bool stale = fs::exists(so, ec) || fs::exists(sum, ec);
  auto rhs = codegen_load(so, sum, body_fp);
  if (!rhs) {
    // Unique temporary names: a process without the lock file may build the same key at once.
    static std::atomic<unsigned> counter{0};
    const std::string tmp = base + ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    const std::string src = tmp + ".c", obj = tmp + ".so", log = tmp + ".log";
    const auto t0 = std::chrono::steady_clock::now();
    if (!codegen_write_file(src, source)) {
      fs::remove(src, ec);
      res.note = "codegen: " + moved + "cannot write to the cache folder " + dir + "; running the interpreter";
      return res;
    }
    ++codegen_compiler_runs;
    const int status = codegen_run_compiler(compiler, src, obj, log, options.compile_timeout);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::string bytes;
    const bool built = status == 0 && codegen_read_file(obj, bytes) &&
                       codegen_write_file(tmp + ".sum", codegen_checksum(bytes) + "\n");
    if (!built) {
      std::ostringstream timeout;
      timeout << "killed after " << options.compile_timeout << " s";
      const std::string failure = status == -1 ? "could not run it"
                                  : status == kCodegenTimedOut
                                      ? timeout.str()
                                      : "exit " + std::to_string(status) + ": " + codegen_first_line(log);
      res.note = "codegen: " + moved + "compiling the RHS with " + compiler + " failed (" + failure +
                 "); running the interpreter";
      codegen_failed().insert(key);
      for (const auto& f : {src, obj, log, tmp + ".sum"}) fs::remove(f, ec);
      return res;
    }
    fs::rename(obj, so, ec);
    if (!ec) fs::rename(tmp + ".sum", sum, ec);
    if (!ec) fs::rename(src, base + ".c", ec);  // kept next to the object for inspection
    for (const auto& f : {src, obj, log, tmp + ".sum"}) fs::remove(f, ec);
    rhs = codegen_load(so, sum, body_fp);
    if (!rhs) {
      res.note = "codegen: " + moved + "the compiled RHS " + so + " does not load; running the interpreter";
      codegen_failed().insert(key);
      return res;
    }
    res.compiled = true;
    std::ostringstream note;
    note.precision(2);
    note << std::fixed << "codegen: " << moved << (stale ? "rebuilt an unusable cache entry, " : "")
         << "compiled the RHS in " << seconds << " s (" << so << ")";
    res.note = note.str();
  } else if (!moved.empty()) {
    res.note = "codegen: " + moved.substr(0, moved.size() - 2);
  }
  loaded[key] = rhs;
  model.use_generated_rhs(std::move(rhs), std::move(code.coefficients));
  res.active = true;
  return res;
}

std::vector<std::string> write_codegen_source(const CompiledModel& model, const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create " + dir + ": " + ec.message());
  const std::string src = dir + "/rhs.c", table = dir + "/coefficients.csv", readme = dir + "/README.md";
  // The compiled source's fingerprint: rhs.c without its comments is byte for byte the cached .c.
  const auto code = model.generated_code(true);
  const std::string fingerprint = codegen_fingerprint(model.generated_code(false).source);
  if (!codegen_write_file(src,
                          code.source + "\nconst char drillbond_codegen_fingerprint[] = \"" + fingerprint + "\";\n"))
    throw std::runtime_error("cannot write " + src);
  std::ostringstream csv;
  csv << "index,value\n";
  for (std::size_t j = 0; j < code.coefficients.size(); ++j)
    csv << j << "," << codegen_literal(code.coefficients[j]) << "\n";
  if (!codegen_write_file(table, csv.str())) throw std::runtime_error("cannot write " + table);
  std::ostringstream md;
  const auto st = model.lowered_stats();
  md << "# Generated RHS\n\n"
     << "`rhs.c` is the C source `--codegen on` compiles for this model (" << model.physical_state_count()
     << " states, " << st.rows << " materialised rows, " << st.nonlinear_ops << " nonlinear ops, " << st.terms
     << " terms), with comments added: the compiled source is this file without its comments.\n\n"
     << "* `v[k]` is bond-variable slot k; the comment on each line names it as `drillbond equations` does\n"
     << "  (`e<n>`, `f<n>`: effort and flow of bond n; `q_<id>`, `p_<id>`: states).\n"
     << "* `x[i]` is state i in the order of `drillbond equations` (\"States\"); `xdot[i]` its derivative.\n"
     << "* `c[j]` is coefficient j, an argument: the model passes its values in (`coefficients.csv` lists\n"
     << "  them, " << code.coefficients.size() << " in all; the comment on each line gives its own). The source\n"
     << "  does not depend on the values, so one compiled object serves every parameter value of this\n"
     << "  structure (every point of a sweep); a value that changes which terms exist (a coefficient that\n"
     << "  becomes 0 is dropped) or a size (a mode count) is another source and another object.\n"
     << "  Coefficients of exactly +1 or -1 (the junction structure's signs) are not in `c`: they are written\n"
     << "  as `+ x[i]` / `- v[j]`, part of the structure.\n"
     << "* A line `v[k] = ...` is one row of the lowered program: a slot a nonlinear op reads, as a linear\n"
     << "  combination of states and earlier nonlinear outputs (every linear equation of `drillbond equations`\n"
     << "  substituted in).\n"
     << "* A loop `for (long i ...)` is a run of rows of one shape; `k = c + first + width*i` points at the\n"
     << "  coefficients of pass i.\n"
     << "* `op(run, K, ...)` runs equation K of the op program (a law, a source, a modulated ratio) through\n"
     << "  the law object, which writes its output slots.\n"
     << "* The `xdot[i] = ...` lines are the state equations with everything substituted; `+=` lines add the\n"
     << "  terms that read nonlinear outputs.\n"
     << "* The energy-audit quadratures are not in the generated code (the host sums them).\n\n"
     << "Compile flags: `";
  for (const auto& f : codegen_flags()) md << f << ' ';
  md << "`. See docs/equation-generation.md, \"Generated code\".\n";
  if (!codegen_write_file(readme, md.str())) throw std::runtime_error("cannot write " + readme);
  return {src, table, readme};
}

}  // namespace drillbond
