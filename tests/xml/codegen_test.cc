// Generated code (compiler/codegen.h): the compiled RHS against the interpreter on every model, against a
// closed form, and the cache, the fallback and corrupt cache entries; the CLI's --codegen and `codegen`.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "compiler/codegen.h"
#include "sim/integrator.h"
#include "xml/model_file.h"

namespace drillbond {
namespace {

namespace fs = std::filesystem;

bool have_c_compiler() { return std::system("command -v cc > /dev/null 2>&1") == 0; }

std::string test_prefix() { return "drillbond_codegen_test_" + std::to_string(::getpid()) + "_"; }

// Removes this process's folders when the tests end.
struct RemoveTestFolders : ::testing::Environment {
  void TearDown() override {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fs::temp_directory_path(), ec))
      if (e.path().filename().string().rfind(test_prefix(), 0) == 0) fs::remove_all(e.path(), ec);
  }
};
const auto* const kRemoveTestFolders = ::testing::AddGlobalTestEnvironment(new RemoveTestFolders);

// A fresh cache folder per test.
std::string fresh_dir(const std::string& name) {
  const auto d = fs::temp_directory_path() / (test_prefix() + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// C text without its /* */ comments and the spaces before them (the compiled source of an annotated one).
std::string strip_comments(std::string s) {
  for (std::size_t a; (a = s.find("/*")) != std::string::npos;) {
    const std::size_t b = s.find("*/", a);
    std::size_t from = a;
    while (from > 0 && s[from - 1] == ' ') --from;
    s.erase(from, (b == std::string::npos ? s.size() : b + 2) - from);
  }
  return s;
}

// Every op kind of the lowered program: a source of t, nonlinear C and R, MTF with a state-dependent
// ratio, MGY (ModDivide), a two-port C-field (LawN), linear R/C/I through junctions.
const char* kKitchenSink = R"xml(<model name="codegen_kitchen_sink">
  <parameter name="m" value="2.0"/>
  <element id="F" type="Se" value="10*sin(3*t)"/>
  <element id="M" type="I" inertance="m" p0="0.3"/>
  <element id="K" type="C" effort="1e3*q + 1e5*q^3" q0="0.01"/>
  <element id="D" type="R" effort="10*f*abs(f)"/>
  <element id="j1" type="1"/>
  <element id="T" type="MTF" ratio="1 + 0.2*sin(t) + 0.1*M.state"/>
  <element id="j2" type="0"/>
  <element id="M2" type="I" inertance="0.5" p0="-0.1"/>
  <element id="G" type="MGY" ratio="2 + 0.5*cos(2*t)"/>
  <element id="j3" type="0"/>
  <element id="CF" type="C-field" laws="2e2*q1 + 50*q2; 50*q1 + 3e2*q2 + 1e4*q2^3" initial="0.02; -0.01"/>
  <element id="j4" type="1"/>
  <element id="R4" type="R" resistance="3"/>
  <element id="C4" type="C" compliance="0.01"/>
  <bond from="F" to="j1"/> <bond from="j1" to="M"/> <bond from="j1" to="K"/> <bond from="j1" to="D"/>
  <bond from="j1" to="T"/> <bond from="T" to="j2"/> <bond from="j2" to="M2"/> <bond from="j2" to="CF"/>
  <bond from="j2" to="G"/> <bond from="G" to="j3"/> <bond from="j3" to="j4"/> <bond from="j4" to="R4"/>
  <bond from="j4" to="CF"/> <bond from="j3" to="C4"/>
  <probe name="v" element="M" quantity="flow"/>
  <simulation t_end="0.5" dt_out="0.01"/>
</model>)xml";

// A chain of n masses and springs (long runs of rows: the contiguous and CSR blocks).
std::string chain_xml(int n) {
  std::ostringstream os;
  os << "<model name=\"chain\">\n<element id=\"F\" type=\"Se\" value=\"sin(7*t)\"/>\n<element id=\"g\" type=\"0\"/>\n"
        "<bond from=\"F\" to=\"g\"/>\n";
  for (int i = 0; i < n; ++i) {
    os << "<element id=\"v" << i << "\" type=\"1\"/><element id=\"m" << i << "\" type=\"I\" inertance=\""
       << 1.0 + 0.01 * i << "\" p0=\"" << 0.001 * i << "\"/>\n<element id=\"s" << i << "\" type=\"0\"/><element id=\"k"
       << i << "\" type=\"C\" compliance=\"" << 1e-3 / (1 + 0.1 * i) << "\"/><element id=\"r" << i
       << "\" type=\"R\" resistance=\"0.05\"/>\n";
    os << "<bond from=\"" << (i ? "s" + std::to_string(i - 1) : std::string("g")) << "\" to=\"v" << i
       << "\"/><bond from=\"v" << i << "\" to=\"m" << i << "\"/><bond from=\"v" << i << "\" to=\"s" << i
       << "\"/><bond from=\"s" << i << "\" to=\"k" << i << "\"/><bond from=\"s" << i << "\" to=\"r" << i << "\"/>\n";
  }
  os << "<simulation t_end=\"0.2\" dt_out=\"0.01\"/>\n</model>\n";
  return os.str();
}

struct NamedModel {
  std::string name;
  std::string text;  // XML text, or empty: `file`
  std::string file;
};

std::vector<NamedModel> every_test_model() {
  std::vector<NamedModel> out;
  for (const char* dir : {"/models", "/tests/reliability/models"})
    for (const auto& e : fs::directory_iterator(std::string(DRILLBOND_SOURCE_DIR) + dir))
      if (e.path().extension() == ".xml") out.push_back({e.path().filename().string(), "", e.path().string()});
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.file < b.file; });
  out.push_back({"kitchen_sink", kKitchenSink, ""});
  out.push_back({"chain_60", chain_xml(60), ""});
  return out;
}

xml::BuiltModel build(const NamedModel& m, bool audit = true) {
  xml::BuildOptions o;
  o.compile.energy_audit = audit;
  return m.text.empty() ? xml::load_file(m.file, o) : xml::load_string(m.text, o);
}

// |a - b| within round-off of the row's size (and of the whole vector's, for rows that cancel).
void expect_close(const std::vector<double>& a, const std::vector<double>& b, double rel, const std::string& what) {
  ASSERT_EQ(a.size(), b.size());
  double scale = 0;
  for (double v : b) scale = std::max(scale, std::fabs(v));
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!std::isfinite(a[i]) || !std::isfinite(b[i])) {  // a model whose start is singular (1/t): the same inf or nan
      EXPECT_EQ(std::fpclassify(a[i]), std::fpclassify(b[i])) << what << " [" << i << "]: " << a[i] << " vs " << b[i];
      EXPECT_EQ(std::signbit(a[i]), std::signbit(b[i])) << what << " [" << i << "]";
      continue;
    }
    EXPECT_LE(std::fabs(a[i] - b[i]), rel * (std::max(std::fabs(a[i]), std::fabs(b[i])) + scale))
        << what << " [" << i << "]: " << a[i] << " vs " << b[i];
  }
}

TEST(Codegen, EveryModelMatchesTheInterpreterAtRandomStatesAndOverAShortRun) {
  if (!have_c_compiler()) GTEST_SKIP() << "no C compiler (cc) in PATH";
  const auto models = every_test_model();
  ASSERT_GE(models.size(), 7u);  // models/ (3), tests/reliability/models (2), two written here
  CodegenOptions opt;
  opt.cache_dir = fresh_dir("every");
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::size_t checked = 0;
  for (const auto& m : models) {
    SCOPED_TRACE(m.name);
    xml::BuiltModel interp, gen;
    try {
      interp = build(m);
      gen = build(m);
    } catch (const ModelError& e) {
      // A reliability model whose <simulation> settings are refused on purpose (tiny_max_step.xml)
      // has no run to compare; every other model must build.
      if (std::string(e.what()).find(": error: simulation ") != std::string::npos) continue;
      throw;
    }
    ++checked;
    const auto res = enable_codegen(*gen.model, opt);
    ASSERT_TRUE(res.active) << res.note;
    ASSERT_TRUE(gen.model->uses_generated_rhs());
    ASSERT_FALSE(interp.model->uses_generated_rhs());
    const std::size_t n = interp.model->state_size(), ne = interp.model->event_count();
    std::vector<double> x0(n), x(n), fa(n), fb(n), ga(ne), gb(ne);
    interp.model->initial_state(x0.data());
    for (double spread : {1e-3, 3e-2, 1.0}) {
      for (int k = 0; k < 8; ++k) {
        for (std::size_t i = 0; i < n; ++i) x[i] = x0[i] + spread * (0.5 * std::fabs(x0[i]) + 1.0) * u(rng);
        const double t = 0.37 * k;
        interp.model->derivatives(t, x.data(), fa.data());
        gen.model->derivatives(t, x.data(), fb.data());
        expect_close(fb, fa, 1e-14, "x'");
        interp.model->event_functions(t, x.data(), ga.data());
        gen.model->event_functions(t, x.data(), gb.data());
        expect_close(gb, ga, 1e-14, "g");
      }
    }
    // A short run: the same trajectory (the integrator sees the same f, to round-off).
    IntegratorSettings is;
    is.t_end = std::min(interp.simulation.t_end, 0.05);
    is.dt_out = is.t_end / 10;
    std::vector<double> ya, yb;
    const auto oa = integrate(*interp.model, is, [&](double, const double* xs) {
      ya.insert(ya.end(), xs, xs + n);
      return true;
    });
    const auto ob = integrate(*gen.model, is, [&](double, const double* xs) {
      yb.insert(yb.end(), xs, xs + n);
      return true;
    });
    EXPECT_EQ(oa.reason, ob.reason);
    EXPECT_EQ(oa.stats.steps, ob.stats.steps);
    expect_close(yb, ya, 1e-10, "x(t)");
  }
  EXPECT_GE(checked, models.size() - 1);  // at most the one refused on purpose
}

// Independent of both programs: the RLC circuit of models/rlc.xml written out by hand,
// p' = V - q/C - R p/L, q' = p/L.
TEST(Codegen, RlcDerivativesMatchTheClosedForm) {
  if (!have_c_compiler()) GTEST_SKIP() << "no C compiler (cc) in PATH";
  auto b = xml::load_file(std::string(DRILLBOND_SOURCE_DIR) + "/models/rlc.xml", {});
  CodegenOptions opt;
  opt.cache_dir = fresh_dir("rlc");
  ASSERT_TRUE(enable_codegen(*b.model, opt).active);
  const ModelLayout layout(*b.model);
  const std::size_t ip = layout.state_index("L"), iq = layout.state_index("C1");
  const double V = 1.0, L = 1.0, C = 0.5, R = 2.0;
  std::vector<double> x(b.model->state_size(), 0.0), f(x.size());
  x[ip] = 0.7;
  x[iq] = -0.3;
  b.model->derivatives(0.0, x.data(), f.data());
  EXPECT_NEAR(f[ip], V - x[iq] / C - R * x[ip] / L, 1e-15);
  EXPECT_NEAR(f[iq], x[ip] / L, 1e-15);
}

// The generated source of a model is the one `drillbond codegen` writes, and it is what the cache holds.
TEST(Codegen, WrittenSourceIsTheCompiledSource) {
  if (!have_c_compiler()) GTEST_SKIP() << "no C compiler (cc) in PATH";
  auto b = xml::load_string(kKitchenSink, {});
  CodegenOptions opt;
  opt.cache_dir = fresh_dir("source");
  const auto res = enable_codegen(*b.model, opt);
  ASSERT_TRUE(res.active);
  const std::string out = fresh_dir("source_out");
  const auto files = write_codegen_source(*b.model, out);
  ASSERT_EQ(files.size(), 3u);
  const std::string cached_c = res.library.substr(0, res.library.size() - 3) + ".c";
  const std::string written = read_text(out + "/rhs.c"), compiled = read_text(cached_c);
  EXPECT_EQ(strip_comments(written), strip_comments(compiled));
  EXPECT_EQ(compiled.find(" 2.0"), std::string::npos) << "a value in the compiled source";
  // The annotated copy gives each line's values: M's inertance m = 2 enters as 1/m = 0.5.
  EXPECT_NE(written.find(" 0.5"), std::string::npos) << written;
  EXPECT_NE(read_text(out + "/README.md").find("drillbond equations"), std::string::npos);
  // coefficients.csv lists c[] in order: its values are the ones the program reads.
  std::ifstream csv(out + "/coefficients.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "index,value");
  std::size_t rows = 0;
  for (; std::getline(csv, line); ++rows) EXPECT_EQ(line.substr(0, line.find(',')), std::to_string(rows));
  EXPECT_EQ(rows, b.model->generated_code().coefficients.size());
}

// A compiler wrapper that counts its runs: the cache must make the second load compile nothing.
std::string counting_compiler(const std::string& dir) {
  const std::string script = dir + "/counting-cc", count = dir + "/count";
  std::ofstream(script) << "#!/bin/sh\necho run >> '" << count << "'\nexec cc \"$@\"\n";
  ::chmod(script.c_str(), 0755);
  return script;
}
int runs_of(const std::string& dir) {
  std::ifstream in(dir + "/count");
  int n = 0;
  for (std::string l; std::getline(in, l);) ++n;
  return n;
}

TEST(Codegen, SecondLoadReusesTheCachedObject) {
  if (!have_c_compiler()) GTEST_SKIP() << "no C compiler (cc) in PATH";
  const std::string tools = fresh_dir("cache_tools");
  CodegenOptions opt;
  opt.cache_dir = fresh_dir("cache");
  opt.compiler = counting_compiler(tools);
  struct stat first {};
  {
    auto a = xml::load_string(kKitchenSink, {});
    const auto r1 = enable_codegen(*a.model, opt);
    ASSERT_TRUE(r1.active) << r1.note;
    EXPECT_TRUE(r1.compiled);
    EXPECT_EQ(runs_of(tools), 1);
    ASSERT_EQ(::stat(r1.library.c_str(), &first), 0);
    // While one run holds it, another run of the same model shares the loaded object.
    auto b = xml::load_string(kKitchenSink, {});
    const auto r2 = enable_codegen(*b.model, opt);
    EXPECT_TRUE(r2.active);
    EXPECT_FALSE(r2.compiled);
    EXPECT_EQ(runs_of(tools), 1);
  }
  // Nothing loaded any more (both models gone, as in a new process): the object comes from the cache
  // file, unchanged.
  codegen_release_unused();
  auto c = xml::load_string(kKitchenSink, {});
  const auto r3 = enable_codegen(*c.model, opt);
  ASSERT_TRUE(r3.active) << r3.note;
  EXPECT_FALSE(r3.compiled);
  EXPECT_EQ(runs_of(tools), 1);
  EXPECT_TRUE(r3.note.empty()) << r3.note;
  struct stat again {};
  ASSERT_EQ(::stat(r3.library.c_str(), &again), 0);
  EXPECT_EQ(first.st_ino, again.st_ino);
  EXPECT_EQ(first.st_mtime, again.st_mtime);
  // No temporary files left behind: .c, .so, .sum and .lock of one entry.
  int files = 0;
  for (const auto& e : fs::directory_iterator(opt.cache_dir)) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 4);
}

std::string with_mass(double m) {
  std::string text = kKitchenSink;
  const std::string value = "value=\"2.0\"";
  std::ostringstream v;
  v.precision(17);
  v << "value=\"" << m << "\"";
  return text.replace(text.find(value), value.size(), v.str());
}

// The coefficients are data: another parameter value is the same source, the same object (no compile),
// and the run reads its own values - its f is the interpreter's for that value, not the first model's.
TEST(Codegen, AnotherParameterValueReusesTheObjectWithItsOwnCoefficients) {
  if (!have_c_compiler()) GTEST_SKIP() << "no C compiler (cc) in PATH";
  const std::string tools = fresh_dir("data_tools");
  CodegenOptions opt;
  opt.cache_dir = fresh_dir("data");
  opt.compiler = counting_compiler(tools);
  auto a = xml::load_string(with_mass(2.0), {});
  auto b = xml::load_string(with_mass(2.5), {}), b_interp = xml::load_string(with_mass(2.5), {});
  EXPECT_EQ(a.model->generated_code().source, b.model->generated_code().source);
  EXPECT_NE(a.model->generated_code().coefficients, b.model->generated_code().coefficients);
  const auto ra = enable_codegen(*a.model, opt), rb = enable_codegen(*b.model, opt);
  ASSERT_TRUE(ra.active && rb.active) << ra.note << rb.note;
  EXPECT_TRUE(ra.compiled);
  EXPECT_FALSE(rb.compiled);
  EXPECT_EQ(ra.library, rb.library);
  EXPECT_EQ(runs_of(tools), 1);
  const std::size_t n = b.model->state_size();
  std::vector<double> x(n), fa(n), fb(n), want(n);
  b.model->initial_state(x.data());
  a.model->derivatives(0.3, x.data(), fa.data());
  b.model->derivatives(0.3, x.data(), fb.data());
  b_interp.model->derivatives(0.3, x.data(), want.data());
  expect_close(fb, want, 1e-14, "x' at m = 2.5");
  const ModelLayout layout(*b.model);
  const std::size_t ip = layout.state_index("M");
  EXPECT_NE(fa[ip], fb[ip]) << "m sets M's flow p/m and so the damper's force in p': the test sees m";
}

// A structural change (one more mass in a chain: other sizes, other indices) is another source,
// another key, another compile; a sweep over it compiles once per structure.
TEST(Codegen, AnotherStructureIsAnotherObject) {
  if (!have_c_compiler()) GTEST_SKIP() << "no C compiler (cc) in PATH";
  const std::string tools = fresh_dir("structure_tools");
  CodegenOptions opt;
  opt.cache_dir = fresh_dir("structure");
  opt.compiler = counting_compiler(tools);
  auto a = xml::load_string(chain_xml(12), {}), b = xml::load_string(chain_xml(13), {});
  const auto ra = enable_codegen(*a.model, opt), rb = enable_codegen(*b.model, opt);
  ASSERT_TRUE(ra.active && rb.active) << ra.note << rb.note;
  EXPECT_TRUE(ra.compiled);
  EXPECT_TRUE(rb.compiled);
  EXPECT_NE(ra.library, rb.library);
  EXPECT_EQ(runs_of(tools), 2);
}

// Threads building runs of one model at once: one compile, one loaded object, each run its own vars.
TEST(Codegen, ConcurrentRunsShareOneCompile) {
  if (!have_c_compiler()) GTEST_SKIP() << "no C compiler (cc) in PATH";
  const std::string tools = fresh_dir("threads_tools");
  CodegenOptions opt;
  opt.cache_dir = fresh_dir("threads");
  opt.compiler = counting_compiler(tools);
  auto ref = xml::load_string(kKitchenSink, {});
  const std::size_t n = ref.model->state_size();
  std::vector<double> x(n), want(n);
  ref.model->initial_state(x.data());
  ref.model->derivatives(0.2, x.data(), want.data());
  std::vector<std::vector<double>> got(4, std::vector<double>(n));
  std::vector<int> active(4, 0);
  std::vector<std::thread> pool;
  for (int k = 0; k < 4; ++k)
    pool.emplace_back([&, k] {
      auto b = xml::load_string(kKitchenSink, {});
      active[k] = enable_codegen(*b.model, opt).active;
      for (int rep = 0; rep < 1000; ++rep) b.model->derivatives(0.2, x.data(), got[k].data());
    });
  for (auto& t : pool) t.join();
  EXPECT_EQ(runs_of(tools), 1);
  for (int k = 0; k < 4; ++k) {
    EXPECT_TRUE(active[k]);
    expect_close(got[k], want, 1e-14, "thread " + std::to_string(k));
  }
}

TEST(Codegen, MissingOrFailingCompilerFallsBackToTheInterpreterWithANote) {
  auto b = xml::load_string(kKitchenSink, {});
  CodegenOptions opt;
  opt.cache_dir = fresh_dir("fallback");
  opt.compiler = "/nonexistent/drillbond/cc";
  const auto r = enable_codegen(*b.model, opt);
  EXPECT_FALSE(r.active);
  EXPECT_FALSE(b.model->uses_generated_rhs());
  EXPECT_NE(r.note.find("no C compiler '/nonexistent/drillbond/cc' found"), std::string::npos) << r.note;
  EXPECT_NE(r.note.find("interpreter"), std::string::npos) << r.note;
  EXPECT_EQ(r.note.find('\n'), std::string::npos);  // one line
  // A compiler that fails (here: `false`) is the same: a note, no throw, the interpreter runs.
  opt.compiler = "false";
  const auto r2 = enable_codegen(*b.model, opt);
  EXPECT_FALSE(r2.active);
  EXPECT_NE(r2.note.find("failed (exit 1"), std::string::npos) << r2.note;
  // A cache folder that cannot exist (under a device file): the temporary folder instead, with a note.
  CodegenOptions bad_dir;
  bad_dir.cache_dir = "/dev/null/drillbond-cache";
  if (have_c_compiler()) {
    codegen_release_unused();
    auto c = xml::load_string(kKitchenSink, {});
    const auto r3 = enable_codegen(*c.model, bad_dir);
    EXPECT_TRUE(r3.active) << r3.note;
    EXPECT_NE(r3.note.find("codegen: the cache folder /dev/null/drillbond-cache is not usable ("), std::string::npos)
        << r3.note;
    EXPECT_NE(r3.note.find("used " + codegen_temp_cache_dir()), std::string::npos) << r3.note;
    EXPECT_EQ(r3.library.rfind(codegen_temp_cache_dir() + "/", 0), 0u) << r3.library;
    EXPECT_EQ(r3.note.find('\n'), std::string::npos);
  }
  std::vector<double> x(b.model->state_size()), f(x.size());
  b.model->initial_state(x.data());
  b.model->derivatives(0.0, x.data(), f.data());
  for (double v : f) EXPECT_TRUE(std::isfinite(v));
  for (const auto& e : fs::directory_iterator(opt.cache_dir))  // the entries' lock files may stay
    if (e.path().extension() != ".lock") ADD_FAILURE() << "left behind: " << e.path();
}

TEST(Codegen, StuckCompilerIsKilledAfterTheTimeout) {
  const std::string tools = fresh_dir("stuck_tools");
  const std::string script = tools + "/stuck-cc";
  std::ofstream(script) << "#!/bin/sh\nexec sleep 30\n";
  ::chmod(script.c_str(), 0755);
  auto b = xml::load_string(kKitchenSink, {});
  CodegenOptions opt;
  opt.cache_dir = fresh_dir("stuck");
  opt.compiler = script;
  opt.compile_timeout = 0.3;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = enable_codegen(*b.model, opt);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(r.active);
  EXPECT_NE(r.note.find("killed after 0.3 s"), std::string::npos) << r.note;
  EXPECT_LT(seconds, 10.0);  // not the script's 30 s
}

TEST(Codegen, CorruptCachedObjectIsRebuiltNotLoaded) {
  if (!have_c_compiler()) GTEST_SKIP() << "no C compiler (cc) in PATH";
  CodegenOptions opt;
  opt.cache_dir = fresh_dir("corrupt");
  codegen_release_unused();  // an earlier test's object of this model would be reused from memory
  std::string so;
  {
    auto a = xml::load_string(kKitchenSink, {});
    const auto r = enable_codegen(*a.model, opt);
    ASSERT_TRUE(r.compiled);
    so = r.library;
  }
  codegen_release_unused();  // unmapped before the file is damaged in place (the cache itself only renames)
  const std::string sum = so.substr(0, so.size() - 3) + ".sum";
  auto check_rebuilt = [&](const char* what) {
    SCOPED_TRACE(what);
    {
      auto interp = xml::load_string(kKitchenSink, {}), gen = xml::load_string(kKitchenSink, {});
      const auto r = enable_codegen(*gen.model, opt);
      ASSERT_TRUE(r.active) << r.note;
      EXPECT_TRUE(r.compiled);
      EXPECT_NE(r.note.find("rebuilt an unusable cache entry"), std::string::npos) << r.note;
      std::vector<double> x(interp.model->state_size()), fa(x.size()), fb(x.size());
      interp.model->initial_state(x.data());
      interp.model->derivatives(0.1, x.data(), fa.data());
      gen.model->derivatives(0.1, x.data(), fb.data());
      expect_close(fb, fa, 1e-14, "x'");
    }
    codegen_release_unused();  // unmapped before the next step damages the file in place
  };
  // 1. Truncated object, old checksum: refused before dlopen.
  fs::resize_file(so, fs::file_size(so) / 3);
  check_rebuilt("truncated");
  // 2. Garbage with a matching checksum file: dlopen refuses it.
  std::ofstream(so, std::ios::binary | std::ios::trunc) << "this is not an ELF file";
  {
    // The checksum format the cache writes: "<size> <fnv1a-64 hex>"; recompute it here independently.
    const std::string bytes = read_text(so);
    unsigned long long h = 1469598103934665603ull;
    for (unsigned char c : bytes) {
      h ^= c;
      h *= 1099511628211ull;
    }
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", h);
    std::ofstream(sum, std::ios::trunc) << bytes.size() << " " << hex << "\n";
  }
  check_rebuilt("garbage");
  // 3. Checksum file missing.
  fs::remove(sum);
  check_rebuilt("no checksum");
}

// ---- the command line ------------------------------------------------------------------------

int run_cli(const std::string& env, const std::string& args, std::string& output) {
  const std::string log = fs::temp_directory_path() / (test_prefix() + "cli.txt");
  const std::string cmd = env + " " + DRILLBOND_BINARY_DIR + "/app/drillbond " + args + " > " + log + " 2>&1";
  const int rc = std::system(cmd.c_str());
  output = read_text(log);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(CodegenCli, NoCompilerIsANoteNotAFailure) {
  const std::string cache = fresh_dir("cli_cache"), out = fresh_dir("cli_out");
  std::string text;
  const int rc = run_cli(
      "DRILLBOND_CODEGEN_CACHE=" + cache + " DRILLBOND_CODEGEN_CC=/nonexistent/cc",
      std::string("simulate ") + DRILLBOND_SOURCE_DIR + "/models/rlc.xml --codegen on --no-plots -q -o " + out, text);
  EXPECT_EQ(rc, 0) << text;
  EXPECT_NE(text.find("note: codegen: no C compiler '/nonexistent/cc' found; running the interpreter"),
            std::string::npos)
      << text;
  EXPECT_TRUE(fs::exists(out + "/results.csv"));
}

TEST(CodegenCli, OnAndOffWriteTheSameResults) {
  if (!have_c_compiler()) GTEST_SKIP() << "no C compiler (cc) in PATH";
  const std::string cache = fresh_dir("cli_cache2"), on = fresh_dir("cli_on"), off = fresh_dir("cli_off");
  const std::string model = std::string(DRILLBOND_SOURCE_DIR) + "/models/rlc.xml";
  std::string t1, t2;
  ASSERT_EQ(
      run_cli("DRILLBOND_CODEGEN_CACHE=" + cache, "simulate " + model + " --codegen on --no-plots -q -o " + on, t1), 0)
      << t1;
  EXPECT_NE(t1.find("note: codegen: compiled the RHS"), std::string::npos) << t1;
  ASSERT_EQ(
      run_cli("DRILLBOND_CODEGEN_CACHE=" + cache, "simulate " + model + " --codegen off --no-plots -q -o " + off, t2),
      0)
      << t2;
  EXPECT_EQ(t2.find("note: codegen"), std::string::npos) << t2;
  // rk-merson on a linear model: the same f to round-off gives the same table (printed to 10+ digits).
  EXPECT_EQ(read_text(on + "/results.csv"), read_text(off + "/results.csv"));
}

// Codegen is on by default: a run without --codegen compiles; with a compiler that fails (`false`)
// it runs on the interpreter with one note and writes the interpreter's results; DRILLBOND_CODEGEN=off
// turns the default off (no note, no compile) and --codegen on still wins over it.
TEST(CodegenCli, DefaultIsOnWithTheInterpreterAsFallback) {
  if (!have_c_compiler()) GTEST_SKIP() << "no C compiler (cc) in PATH";
  const std::string cache = fresh_dir("cli_default"), tools = fresh_dir("cli_default_tools");
  const std::string model = std::string(DRILLBOND_SOURCE_DIR) + "/models/single_span_contact.xml";
  // DRILLBOND_CODEGEN=on is the default as if unset (the suite may run with off in its environment).
  const std::string cc =
      "DRILLBOND_CODEGEN=on DRILLBOND_CODEGEN_CACHE=" + cache + " DRILLBOND_CODEGEN_CC=" + counting_compiler(tools);
  auto simulate = [&](const std::string& env, const std::string& extra, const std::string& out, std::string& text) {
    return run_cli(env, "simulate " + model + " --t-end 0.2 --no-plots" + extra + " -o " + fresh_dir(out), text);
  };
  std::string on, fallback, off, forced;
  ASSERT_EQ(simulate(cc, "", "cli_default_on", on), 0) << on;
  EXPECT_NE(on.find("note: codegen: compiled the RHS"), std::string::npos) << on;
  EXPECT_EQ(runs_of(tools), 1);
  ASSERT_EQ(simulate("DRILLBOND_CODEGEN=on DRILLBOND_CODEGEN_CACHE=" + cache + " DRILLBOND_CODEGEN_CC=false", "",
                     "cli_default_fb", fallback),
            0)
      << fallback;
  const std::string note = "note: codegen: compiling the RHS with ";
  ASSERT_NE(fallback.find(note), std::string::npos) << fallback;
  EXPECT_EQ(fallback.find(note), fallback.rfind(note)) << "the note once: " << fallback;
  EXPECT_NE(fallback.find("failed (exit 1"), std::string::npos) << fallback;
  ASSERT_EQ(simulate(cc + " DRILLBOND_CODEGEN=off", "", "cli_default_off", off), 0) << off;
  EXPECT_EQ(off.find("note: codegen"), std::string::npos) << off;
  EXPECT_EQ(runs_of(tools), 1);
  ASSERT_EQ(simulate(cc + " DRILLBOND_CODEGEN=off", " --codegen on", "cli_default_forced", forced), 0) << forced;
  EXPECT_EQ(forced.find("codegen: compil"), std::string::npos) << "the cached object, no compile: " << forced;
  EXPECT_EQ(runs_of(tools), 1);
  const std::string base = fs::temp_directory_path() / test_prefix();
  for (const char* c : {"/wob150/results.csv", "/wob350/results.csv"}) {  // the model's two cases
    SCOPED_TRACE(c);
    const std::string reference = read_text(base + "cli_default_off" + c);
    ASSERT_FALSE(reference.empty());
    EXPECT_EQ(read_text(base + "cli_default_on" + c), reference);
    EXPECT_EQ(read_text(base + "cli_default_fb" + c), reference);
    EXPECT_EQ(read_text(base + "cli_default_forced" + c), reference);
  }
  // run.json says which RHS ran: the same numbers, but a researcher must be able to tell.
  const auto rhs_of = [&](const std::string& out) {
    const std::string json = read_text(base + out + "/wob350/run.json");
    for (const char* v : {"generated", "interpreter"})
      if (json.find(std::string("\"rhs\": \"") + v + "\"") != std::string::npos) return std::string(v);
    return std::string("missing");
  };
  EXPECT_EQ(rhs_of("cli_default_on"), "generated");
  EXPECT_EQ(rhs_of("cli_default_fb"), "interpreter");
  EXPECT_EQ(rhs_of("cli_default_off"), "interpreter");
  EXPECT_EQ(rhs_of("cli_default_forced"), "generated");
}

// Two processes compiling one structure into one empty cache at once (as ctest -j2 does): both run the
// generated code, the compiler runs once (the entry's lock), and the entry is whole afterwards.
TEST(CodegenCli, TwoProcessesShareOneCompile) {
  if (!have_c_compiler()) GTEST_SKIP() << "no C compiler (cc) in PATH";
  const std::string cache = fresh_dir("cli_two"), tools = fresh_dir("cli_two_tools");
  const std::string slow_cc = tools + "/slow-cc";  // holds the lock long enough for the other to wait
  std::ofstream(slow_cc) << "#!/bin/sh\necho run >> '" << tools << "/count'\nsleep 1\nexec cc \"$@\"\n";
  ::chmod(slow_cc.c_str(), 0755);
  const std::string model = std::string(DRILLBOND_SOURCE_DIR) + "/models/rlc.xml";
  const std::string cmd = "DRILLBOND_CODEGEN_CACHE=" + cache + " DRILLBOND_CODEGEN_CC=" + slow_cc + " " +
                          DRILLBOND_BINARY_DIR + "/app/drillbond simulate " + model + " --codegen on --no-plots -o ";
  const std::string log = fs::temp_directory_path() / (test_prefix() + "two");
  const int rc = std::system(
      ("(" + cmd + log + "_a > " + log + "_a.txt 2>&1 & " + cmd + log + "_b > " + log + "_b.txt 2>&1 & wait)").c_str());
  ASSERT_EQ(rc, 0);
  for (const char* k : {"_a", "_b"}) {
    const std::string text = read_text(log + k + ".txt");
    EXPECT_EQ(text.find("interpreter"), std::string::npos) << text;
    EXPECT_EQ(text.find("unusable"), std::string::npos) << text;
    EXPECT_TRUE(fs::exists(log + k + "/results.csv")) << text;
  }
  EXPECT_EQ(runs_of(tools), 1);
  EXPECT_EQ(read_text(log + "_a/results.csv"), read_text(log + "_b/results.csv"));
  int so = 0;
  for (const auto& e : fs::directory_iterator(cache)) so += e.path().extension() == ".so";
  EXPECT_EQ(so, 1);
  fs::remove_all(log + "_a");
  fs::remove_all(log + "_b");
}

// A sweep over a numeric parameter (WOB) compiles once and reuses the object for every point, its
// rows equal the interpreter sweep's; a sweep over the mode count compiles one object per count.
const char* kCodegenSweepModel = R"xml(<model name="codegen_sweep">
  <parameter name="WOB" value="150e3"/>
  <parameter name="N" value="3"/>
  <component id="bha" type="ModalBeamSpan" length="26" youngs_modulus="207e9" density="7850"
             outer_diameter="0.2032" inner_diameter="0.0714375" axial_load="WOB" modes="N" damping_ratio="0.03"
             initial_amplitude="0.03" initial_velocity_amplitude="0.15" initial_mode="1">
    <point name="contact" x="0.45*26"/>
  </component>
  <component id="wall" type="WellboreContact" clearance="0.05" stiffness="1e10" exponent="1.5"/>
  <component id="unb" type="MassImbalance" mass="100" eccentricity="0.005" rpm="100"/>
  <connect from="bha.contact" to="wall.port"/>
  <connect from="unb.port" to="bha.contact"/>
  <probe name="w_c" component="bha" output="contact.displacement"/>
  <probe name="F_c" component="wall" output="force"/>
  <simulation t_end="0.2" dt_out="1e-3"/>
</model>)xml";

TEST(CodegenCli, SweepCompilesOncePerStructure) {
  if (!have_c_compiler()) GTEST_SKIP() << "no C compiler (cc) in PATH";
  const std::string dir = fresh_dir("cli_sweep"), tools = fresh_dir("cli_sweep_tools");
  std::ofstream(dir + "/m.xml") << kCodegenSweepModel;
  const std::string env = "DRILLBOND_CODEGEN_CACHE=" + dir + "/cache DRILLBOND_CODEGEN_CC=" + counting_compiler(tools);
  const std::string sweep = "sweep " + dir + "/m.xml --analysis simulate --no-plots -j 2 ";
  std::string t_on, t_off, t_modes;
  ASSERT_EQ(run_cli(env, sweep + "--range WOB=100e3:300e3:6 --codegen on -o " + dir + "/on", t_on), 0) << t_on;
  EXPECT_EQ(runs_of(tools), 1) << t_on;
  EXPECT_NE(t_on.find("note: codegen: compiled the RHS"), std::string::npos) << t_on;
  ASSERT_EQ(run_cli(env, sweep + "--range WOB=100e3:300e3:6 --codegen off -o " + dir + "/off", t_off), 0) << t_off;
  EXPECT_EQ(runs_of(tools), 1);
  // Rows equal but for the wall time: the same steps and the same maxima (shortest round-trip form).
  auto rows = [](const std::string& csv) {
    std::vector<std::string> out;
    std::istringstream in(read_text(csv));
    for (std::string line; std::getline(in, line);)
      if (!line.empty() && line[0] != '#') out.push_back(line.substr(0, line.rfind(',')));
    return out;
  };
  const auto on = rows(dir + "/on/sweep.csv"), off = rows(dir + "/off/sweep.csv");
  ASSERT_EQ(on.size(), 7u);  // header and six points
  EXPECT_EQ(on, off);
  EXPECT_NE(on[1].substr(on[1].find(',')), on[6].substr(on[6].find(','))) << "WOB reaches the rows";
  ASSERT_EQ(run_cli(env, sweep + "--range N=2:4:3 --codegen on -o " + dir + "/modes", t_modes), 0) << t_modes;
  EXPECT_EQ(runs_of(tools), 3) << "N = 3 is the first sweep's structure (cached); 2 and 4 are new: " << t_modes;
}

TEST(CodegenCli, CodegenCommandWritesSourceAndReadme) {
  const std::string out = fresh_dir("cli_src");
  std::string text;
  ASSERT_EQ(run_cli("", std::string("codegen ") + DRILLBOND_SOURCE_DIR + "/models/rlc.xml -o " + out, text), 0) << text;
  const std::string src = read_text(out + "/rhs.c");
  EXPECT_NE(src.find("void drillbond_rhs("), std::string::npos);
  EXPECT_NE(src.find("/* dp_L/dt: c["), std::string::npos) << src;  // the slot and its coefficients' values
  EXPECT_TRUE(fs::exists(out + "/coefficients.csv"));
  EXPECT_TRUE(fs::exists(out + "/README.md"));
}

TEST(CodegenCli, BadCodegenAttributeNamesFileAndLine) {
  const std::string dir = fresh_dir("cli_bad");
  std::ofstream(dir + "/bad.xml") << "<model name=\"bad\">\n<element id=\"V\" type=\"Se\" value=\"1\"/>\n"
                                     "<element id=\"C\" type=\"C\" compliance=\"1\"/>\n<bond from=\"V\" to=\"C\"/>\n"
                                     "<simulation t_end=\"1\" codegen=\"yes\"/>\n</model>\n";
  std::string text;
  EXPECT_EQ(run_cli("", "simulate " + dir + "/bad.xml --no-plots -q -o " + dir + "/out", text), 1) << text;
  EXPECT_NE(text.find("bad.xml:5: error: simulation codegen must be 'on' or 'off'"), std::string::npos) << text;
}

}  // namespace
}  // namespace drillbond
