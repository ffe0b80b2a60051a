#include "plot/figure.h"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <thread>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace drillbond::plot;

namespace {

constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();  // a gap in a series

// Colours the renderer assigns to series 0, 1, 2 (Okabe–Ito) and to reference lines.
const std::string kC0 = "#0072B2", kC1 = "#D55E00", kC2 = "#009E73", kRefColour = "#5A5A5A";

class PlotTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    // The pid keeps concurrent runs of this suite (parallel builds, CI beside a local run) apart.
    dir_ =
        fs::temp_directory_path() / (std::string("drillbond_plot_") + info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

struct Poly {
  std::string stroke, fill;
  std::vector<std::pair<double, double>> pts;
};

struct Svg {
  tinyxml2::XMLDocument doc;
  std::vector<Poly> polys;
  std::vector<std::string> texts;

  explicit Svg(const std::string& file) {
    EXPECT_EQ(doc.LoadFile(file.c_str()), tinyxml2::XML_SUCCESS) << file << ": " << doc.ErrorStr();
    if (doc.RootElement()) walk(doc.RootElement());
  }
  static std::string all_text(const tinyxml2::XMLNode* n) {
    std::string s;
    for (auto* c = n->FirstChild(); c; c = c->NextSibling()) {
      if (c->ToText()) s += c->Value();
      else s += all_text(c);
    }
    return s;
  }
  void walk(const tinyxml2::XMLElement* e) {
    const std::string name = e->Name();
    if (name == "polyline") {
      Poly p;
      p.stroke = e->Attribute("stroke") ? e->Attribute("stroke") : "";
      p.fill = e->Attribute("fill") ? e->Attribute("fill") : "";
      std::istringstream in(e->Attribute("points") ? e->Attribute("points") : "");
      std::string tok;
      while (in >> tok) {
        const auto comma = tok.find(',');
        p.pts.emplace_back(std::stod(tok.substr(0, comma)), std::stod(tok.substr(comma + 1)));
      }
      polys.push_back(std::move(p));
    }
    if (name == "text") texts.push_back(all_text(e));
    for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) walk(c);
  }
  // Unfilled polylines drawn in a colour (the data lines; legend samples are 2-point lines).
  std::vector<const Poly*> lines(const std::string& colour, std::size_t min_points = 3) const {
    std::vector<const Poly*> out;
    for (const auto& p : polys)
      if (p.stroke == colour && p.fill == "none" && p.pts.size() >= min_points) out.push_back(&p);
    return out;
  }
  bool has_text(const std::string& t) const { return std::find(texts.begin(), texts.end(), t) != texts.end(); }
};

Series ramp(const std::string& label, int n, double offset, Series::Style style = Series::Style::Line) {
  Series s{label, {}, {}, style};
  for (int i = 0; i < n; ++i) {
    s.x.push_back(i * 0.1);
    s.y.push_back(std::sin(i * 0.1) + offset);
  }
  return s;
}

bool png_available() { return device_available("pngcairo"); }

}  // namespace

TEST_F(PlotTest, SvgIsXmlWithSvgRootTitleLabelsAndRealText) {
  Figure f;
  f.title = "Bit whirl #1";  // '#' is PLplot's escape char: must come out literally
  f.x_label = "time t [s]";
  f.y_label = "displacement w_c [µm]";
  f.series = {ramp("only", 50, 0.0)};
  const auto r = write_figure(f, path("fig"), true, false);
  ASSERT_EQ(r.files, std::vector<std::string>{path("fig") + ".svg"});
  EXPECT_TRUE(r.warnings.empty());
  Svg svg(path("fig.svg"));
  ASSERT_NE(svg.doc.RootElement(), nullptr);
  EXPECT_STREQ(svg.doc.RootElement()->Name(), "svg");
  EXPECT_TRUE(svg.has_text("Bit whirl #1"));
  EXPECT_TRUE(svg.has_text("time t [s]"));
  EXPECT_TRUE(svg.has_text("displacement w_c [µm]"));  // UTF-8 survives as real text
  EXPECT_TRUE(svg.has_text("0")) << "numeric tick labels are text elements";
  // One series -> no legend.
  EXPECT_FALSE(svg.has_text("only"));
}

TEST_F(PlotTest, OneSolidSeriesIsOnePolylineWithAllPoints) {
  Figure f;
  f.series = {ramp("a", 200, 0.0)};
  write_figure(f, path("one"), true, false);
  Svg svg(path("one.svg"));
  const auto lines = svg.lines(kC0, 2);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0]->pts.size(), 200u);
  // x strictly increasing in page coordinates, as in the data.
  for (std::size_t i = 1; i < lines[0]->pts.size(); ++i) EXPECT_GT(lines[0]->pts[i].first, lines[0]->pts[i - 1].first);
}

TEST_F(PlotTest, LongSeriesIsChunkedByPlplotButContiguous) {
  // PLplot's core hands lines to the driver in chunks of 256 points sharing end points.
  Figure f;
  f.series = {ramp("a", 1000, 0.0)};
  write_figure(f, path("long"), true, false);
  Svg svg(path("long.svg"));
  const auto lines = svg.lines(kC0, 2);
  ASSERT_EQ(lines.size(), 4u);  // ceil(999 / 255)
  std::size_t total = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    total += lines[i]->pts.size();
    if (i > 0) {
      EXPECT_EQ(lines[i]->pts.front(), lines[i - 1]->pts.back());
    }
  }
  EXPECT_EQ(total - (lines.size() - 1), 1000u);
}

TEST_F(PlotTest, ThreeSeriesGetDistinctColoursStylesAndALegend) {
  Figure f;
  f.title = "three";
  f.series = {ramp("alpha", 100, 0.0), ramp("beta", 100, 1.0), ramp("gamma", 100, 2.0)};
  write_figure(f, path("three"), true, false);
  Svg svg(path("three.svg"));
  // Series 0 is solid: exactly one data polyline with all points.
  const auto l0 = svg.lines(kC0);
  ASSERT_EQ(l0.size(), 1u);
  EXPECT_EQ(l0[0]->pts.size(), 100u);
  // Series 1 and 2 are dashed: PLplot's svg driver has no native dashes, so
  // the core emits one polyline per dash — many, but in their own colour.
  EXPECT_GT(svg.lines(kC1, 2).size(), 5u);
  EXPECT_GT(svg.lines(kC2, 2).size(), 5u);
  // Exactly three distinct data colours (besides black frame, grey grid / legend frame).
  std::set<std::string> colours;
  for (const auto& p : svg.polys)
    if (p.fill == "none" && p.stroke != "#000000" && p.stroke != "#DEDEDE" && p.stroke != "#969696")
      colours.insert(p.stroke);
  EXPECT_EQ(colours, (std::set<std::string>{kC0, kC1, kC2}));
  // Legend: labels as text and one 2-point sample line per entry.
  EXPECT_TRUE(svg.has_text("alpha"));
  EXPECT_TRUE(svg.has_text("beta"));
  EXPECT_TRUE(svg.has_text("gamma"));
  int samples0 = 0;
  for (const auto& p : svg.polys)
    if (p.stroke == kC0 && p.pts.size() == 2) ++samples0;
  EXPECT_EQ(samples0, 1);
}

TEST_F(PlotTest, NaNBreaksTheLineAndNeverReachesTheFile) {
  Figure f;
  auto s = ramp("a", 100, 0.0);
  s.y[50] = kMissing;
  s.x[70] = kMissing;
  f.series = {s};
  write_figure(f, path("nan"), true, false);
  Svg svg(path("nan.svg"));
  const auto lines = svg.lines(kC0, 2);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0]->pts.size(), 50u);
  EXPECT_EQ(lines[1]->pts.size(), 19u);
  EXPECT_EQ(lines[2]->pts.size(), 29u);
  for (const auto& p : svg.polys)
    for (const auto& [px, py] : p.pts) ASSERT_TRUE(std::isfinite(px) && std::isfinite(py)) << p.stroke;
}

TEST_F(PlotTest, EmptyAndAllNaNSeriesAreSkippedWithWarnings) {
  Figure f;
  f.series = {Series{"empty", {}, {}}, ramp("ok", 20, 0.0), Series{"allnan", {1, 2}, {kMissing, kMissing}}};
  const auto r = write_figure(f, path("skip"), true, false);
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_NE(r.warnings[0].find("'empty'"), std::string::npos);
  EXPECT_NE(r.warnings[1].find("'allnan'"), std::string::npos);
  Svg svg(path("skip.svg"));
  // The surviving series keeps its colour slot (index 1).
  EXPECT_EQ(svg.lines(kC1, 2).size() > 0, true);
  EXPECT_TRUE(svg.lines(kC0, 2).empty());
  // Only one series drawn -> no legend.
  EXPECT_FALSE(svg.has_text("ok"));
}

TEST_F(PlotTest, ConstantSeriesGetsANonDegenerateRange) {
  Figure f;
  f.series = {Series{"c", {0, 1, 2, 3}, {5, 5, 5, 5}}};
  EXPECT_NO_THROW(write_figure(f, path("const"), true, false));
  Svg svg(path("const.svg"));
  const auto lines = svg.lines(kC0, 2);
  ASSERT_EQ(lines.size(), 1u);
  for (const auto& pt : lines[0]->pts) EXPECT_TRUE(std::isfinite(pt.second));
  EXPECT_TRUE(svg.has_text("5.0"));  // value sits inside a window of +-10 %
  // All-zero constant: window [-1, 1].
  f.series = {Series{"z", {0, 1}, {0, 0}}};
  write_figure(f, path("zero"), true, false);
  Svg z(path("zero.svg"));
  EXPECT_TRUE(z.has_text("-1.0") || z.has_text("-1"));
  // Single point.
  f.series = {Series{"p", {2}, {3}}};
  EXPECT_NO_THROW(write_figure(f, path("single"), true, false));
}

TEST_F(PlotTest, MillionPointSeriesIsDecimatedButKeepsItsExtremes) {
  const std::size_t n = 1'000'000;
  Figure f;
  f.y_range = std::pair{-10.0, 10.0};
  f.horizontal_lines = {7.5, -6.25};  // reference lines at the spike values, to compare page coordinates
  Series s{"big", std::vector<double>(n), std::vector<double>(n)};
  for (std::size_t i = 0; i < n; ++i) {
    s.x[i] = static_cast<double>(i) * 1e-6;
    s.y[i] = std::sin(s.x[i] * 200.0);
  }
  s.y[333'333] = 7.5;
  s.y[777'777] = -6.25;
  f.series = {s};
  write_figure(f, path("big"), true, false);
  EXPECT_LT(fs::file_size(path("big.svg")), 1'000'000u);
  Svg svg(path("big.svg"));
  double ymax = -1e300, ymin = 1e300;
  std::size_t npts = 0;
  for (const auto* p : svg.lines(kC0, 2)) {
    npts += p->pts.size();
    for (const auto& pt : p->pts) {
      ymax = std::max(ymax, pt.second);
      ymin = std::min(ymin, pt.second);
    }
  }
  EXPECT_LT(npts, 10'000u);
  EXPECT_GT(npts, 1'000u);
  std::vector<double> ref_y;
  for (const auto& p : svg.polys)
    if (p.stroke == kRefColour && p.pts.size() == 2 && p.pts[0].second == p.pts[1].second)
      ref_y.push_back(p.pts[0].second);
  ASSERT_FALSE(ref_y.empty());
  const auto [rmin, rmax] = std::minmax_element(ref_y.begin(), ref_y.end());
  EXPECT_NEAR(ymax, *rmax, 0.02);  // the 7.5 spike reaches the 7.5 reference line
  EXPECT_NEAR(ymin, *rmin, 0.02);  // and the -6.25 dip the -6.25 line
}

TEST_F(PlotTest, EqualAspectMakesACircleRound) {
  Figure f;
  f.equal_aspect = true;
  Series c{"circle", {}, {}};
  for (int i = 0; i <= 200; ++i) {
    c.x.push_back(std::cos(i * 2 * std::numbers::pi / 200));
    c.y.push_back(std::sin(i * 2 * std::numbers::pi / 200));
  }
  f.series = {c};
  write_figure(f, path("circle"), true, false);
  Svg svg(path("circle.svg"));
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto* p : svg.lines(kC0, 2))
    for (const auto& pt : p->pts) {
      x0 = std::min(x0, pt.first);
      x1 = std::max(x1, pt.first);
      y0 = std::min(y0, pt.second);
      y1 = std::max(y1, pt.second);
    }
  ASSERT_GT(x1 - x0, 50.0);
  EXPECT_NEAR((x1 - x0) / (y1 - y0), 1.0, 0.01);
}

TEST_F(PlotTest, PointsStyleDrawsFilledMarkers) {
  Figure f;
  f.series = {Series{"pts", {0, 1, 2, 3, 4}, {0, 1, 4, 9, 16}, Series::Style::Points}};
  write_figure(f, path("pts"), true, false);
  Svg svg(path("pts.svg"));
  EXPECT_TRUE(svg.lines(kC0, 2).empty());
  int markers = 0;
  for (const auto& p : svg.polys)
    if (p.fill == kC0) ++markers;
  EXPECT_EQ(markers, 5);
}

TEST_F(PlotTest, PngHasMagicBytes) {
  if (!png_available()) GTEST_SKIP() << "pngcairo device not available";
  Figure f;
  f.title = "png";
  f.series = {ramp("a", 100, 0.0), ramp("b", 100, 0.5)};
  const auto r = write_figure(f, path("fig"));
  ASSERT_EQ(r.files.size(), 2u);
  EXPECT_EQ(r.files[1], path("fig") + ".png");
  std::ifstream in(path("fig.png"), std::ios::binary);
  char magic[8]{};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_GT(fs::file_size(path("fig.png")), 10'000u);
}

TEST_F(PlotTest, MissingPngDeviceIsAWarningNotACrash) {
  ::setenv("DRILLBOND_PLOT_DISABLE_PNG", "1", 1);
  Figure f;
  f.series = {ramp("a", 10, 0.0)};
  const auto r = write_figure(f, path("nopng"));
  ::unsetenv("DRILLBOND_PLOT_DISABLE_PNG");
  EXPECT_EQ(r.files, std::vector<std::string>{path("nopng") + ".svg"});
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("pngcairo"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("nopng.png")));
}

TEST_F(PlotTest, UnwritablePathThrowsWithPath) {
  { std::ofstream(path("afile")) << "x"; }
  const std::string bad = path("afile") + "/sub/fig";  // parent is a regular file: fails even for root
  Figure f;
  f.series = {ramp("a", 10, 0.0)};
  try {
    write_figure(f, bad);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
  MultiPanel m;
  m.panels = {f};
  EXPECT_THROW(write_panels(m, bad), std::runtime_error);
  // The library still works afterwards (no PLplot state left behind).
  EXPECT_NO_THROW(write_figure(f, path("after"), true, false));
}

TEST_F(PlotTest, MalformedInputThrowsWithPath) {
  Figure f;
  f.series = {Series{"bad", {1, 2, 3}, {1, 2}}};
  try {
    write_figure(f, path("bad"));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path("bad")), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("'bad'"), std::string::npos);
  }
  Figure g;
  g.series = {ramp("a", 10, 0.0)};
  g.x_range = std::pair{1.0, 1.0};
  EXPECT_THROW(write_figure(g, path("bad2")), std::runtime_error);
  MultiPanel m;
  m.columns = 0;
  EXPECT_THROW(write_panels(m, path("bad3")), std::runtime_error);
}

TEST_F(PlotTest, PanelsStackWithAllLabelsAndPageTitle) {
  MultiPanel m;
  m.title = "Bit response";
  const char* ylabels[] = {"w_c [m]", "v_c [m/s]", "F_c [N]"};
  for (int k = 0; k < 3; ++k) {
    Figure p;
    p.x_label = "time t [s]";
    p.y_label = ylabels[k];
    p.series = {ramp("s", 100, k)};
    m.panels.push_back(p);
  }
  const auto r = write_panels(m, path("panels"), true, false);
  ASSERT_EQ(r.files.size(), 1u);
  Svg svg(path("panels.svg"));
  EXPECT_TRUE(svg.has_text("Bit response"));
  for (const char* l : ylabels) EXPECT_TRUE(svg.has_text(l)) << l;
  EXPECT_EQ(std::count(svg.texts.begin(), svg.texts.end(), "time t [s]"), 3);
  EXPECT_EQ(svg.lines(kC0).size(), 3u);  // one solid series per panel
  // Stacked panels share the left frame edge: compare the leftmost x of each data line.
  std::vector<double> left;
  for (const auto* p : svg.lines(kC0)) left.push_back(p->pts.front().first);
  EXPECT_NEAR(left[0], left[1], 1e-6);
  EXPECT_NEAR(left[1], left[2], 1e-6);

  m.columns = 2;
  EXPECT_NO_THROW(write_panels(m, path("grid"), true, false));
  EXPECT_EQ(Svg(path("grid.svg")).lines(kC0).size(), 3u);
}

TEST_F(PlotTest, ConcurrentWritersAreSerialised) {
  // (string built with append: GCC 12 -Wrestrict false positive on "literal" + std::string&&)
  const auto title = [](int t) { return std::string("thread ").append(std::to_string(t)); };
  const auto file = [this](int t, const char* ext) {
    return path(std::string("t").append(std::to_string(t)).append(ext));
  };
  std::vector<std::thread> threads;
  std::vector<int> ok(6, 0);
  for (int t = 0; t < 6; ++t)
    threads.emplace_back([&, t] {
      Figure f;
      f.title = title(t);
      f.series = {ramp("a", 500, t), ramp("b", 500, -t)};
      const auto r = write_figure(f, file(t, ""));
      ok[t] = !r.files.empty();
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 6; ++t) {
    EXPECT_EQ(ok[t], 1);
    Svg svg(file(t, ".svg"));
    EXPECT_TRUE(svg.has_text(title(t)));
  }
}

namespace {

// Filled polygons of the SVG by colour (PLplot writes fills as <polygon fill=...>).
std::map<std::string, std::vector<std::vector<std::pair<double, double>>>> fills(const std::string& file) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(file.c_str()), tinyxml2::XML_SUCCESS);
  std::map<std::string, std::vector<std::vector<std::pair<double, double>>>> out;
  std::function<void(const tinyxml2::XMLElement*)> walk = [&](const tinyxml2::XMLElement* e) {
    const std::string name = e->Name();
    const char* fill = e->Attribute("fill");
    if ((name == "polygon" || name == "polyline") && fill && std::string(fill) != "none") {
      std::vector<std::pair<double, double>> pts;
      std::istringstream in(e->Attribute("points") ? e->Attribute("points") : "");
      std::string tok;
      while (in >> tok) {
        const auto comma = tok.find(',');
        pts.emplace_back(std::stod(tok.substr(0, comma)), std::stod(tok.substr(comma + 1)));
      }
      out[fill].push_back(std::move(pts));
    }
    for (auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) walk(c);
  };
  if (doc.RootElement()) walk(doc.RootElement());
  return out;
}

std::string hex(Colour c) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02X%02X%02X", c.r, c.g, c.b);
  return buf;
}

}  // namespace

TEST(HeatColour, IsViridis) {
  // matplotlib's viridis table (van der Walt & Smith 2015): entries 0, 128 and 255 as 8-bit RGB.
  const Colour lo = heat_colour(0.0), mid = heat_colour(128.0 / 255.0), hi = heat_colour(1.0);
  EXPECT_EQ(hex(lo), "#440154");
  EXPECT_EQ(hex(hi), "#FDE725");
  EXPECT_NEAR(mid.r, 33, 2);  // 0.127568, 0.566949, 0.550556
  EXPECT_NEAR(mid.g, 145, 2);
  EXPECT_NEAR(mid.b, 140, 2);
  EXPECT_EQ(hex(heat_colour(-3.0)), "#440154");  // clamped
  EXPECT_EQ(hex(heat_colour(7.0)), "#FDE725");
}

TEST_F(PlotTest, HeatMapColoursCellsByValueWithBarAndLabels) {
  HeatMap m;
  m.title = "severity map";
  m.x_label = "rpm [rpm]";
  m.y_label = "WOB [N]";
  m.value_label = "severity [1]";
  m.x = {40, 60, 80};
  m.y = {50e3, 100e3};
  m.values = {0.0, 1.0,      2.0,  // WOB 50 kN
              3.0, kMissing, 5.0};
  const auto res = write_heat_map(m, path("map"), true, false);
  ASSERT_EQ(res.files.size(), 1u);
  const auto by_colour = fills(path("map.svg"));
  // The lowest value takes the bottom of the scale, the highest its top: one cell plus the bar's end stripe each.
  ASSERT_TRUE(by_colour.count("#440154"));
  ASSERT_TRUE(by_colour.count("#FDE725"));
  EXPECT_EQ(by_colour.at("#440154").size(), 2u);
  EXPECT_EQ(by_colour.at("#FDE725").size(), 2u);
  // The cells: 5 finite values; with the 256 stripes of the bar.
  std::size_t n = 0;
  for (const auto& [colour, polys] : by_colour) n += polys.size();
  EXPECT_EQ(n, 5u + 256u);
  // Value 0 is the bottom-left cell, value 5 the top-right (PLplot's SVG points are y-up under a
  // flipping transform); the largest
  // polygon of each colour is the cell (the stripes are thin).
  auto biggest = [](const std::vector<std::vector<std::pair<double, double>>>& polys) {
    const std::vector<std::pair<double, double>>* best = nullptr;
    double best_area = -1;
    for (const auto& p : polys) {
      double xlo = 1e300, xhi = -1e300, ylo = 1e300, yhi = -1e300;
      for (auto [x, y] : p)
        xlo = std::min(xlo, x), xhi = std::max(xhi, x), ylo = std::min(ylo, y), yhi = std::max(yhi, y);
      if ((xhi - xlo) * (yhi - ylo) > best_area) best_area = (xhi - xlo) * (yhi - ylo), best = &p;
    }
    return *best;
  };
  const auto low = biggest(by_colour.at("#440154")), high = biggest(by_colour.at("#FDE725"));
  EXPECT_LT(low[0].first, high[0].first);
  EXPECT_LT(low[0].second, high[0].second);
  Svg svg(path("map.svg"));
  for (const char* t : {"severity map", "rpm [rpm]", "WOB [N]", "severity [1]"}) EXPECT_TRUE(svg.has_text(t)) << t;
}

TEST_F(PlotTest, HeatMapBadInputThrowsWithPath) {
  HeatMap m;
  m.x = {1, 2};
  m.y = {1};
  m.values = {1.0};  // 1 value for 2 cells
  EXPECT_THROW(
      try { write_heat_map(m, path("bad"), true, false); } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(path("bad")), std::string::npos) << e.what();
        throw;
      },
      std::runtime_error);
  m.values = {1.0, 2.0};
  m.x = {2, 1};  // descending
  EXPECT_THROW(write_heat_map(m, path("bad"), true, false), std::runtime_error);
}
