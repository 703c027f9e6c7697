// The six plots of homework 4 and their overview, checked on their pixels: each figure exists as a
// whole PNG and a whole one-page PDF; the plot areas (the black border boxes, found by pixel
// analysis) are the same in all six so they tile; the input figure has two panels (torques, thrust)
// and the overview six cells (seven boxes: the input's cell holds two).
#include "figures/plots.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "app/commands.h"
#include "figures/gnuplot.h"
#include "output/picture_files.h"
#include "platform/child_process.h"
#include "render/media.h"
#include "scene/scene.h"

#define STB_IMAGE_IMPLEMENTATION
#include <stb_image.h>

namespace hummingbird {
namespace {
namespace fs = std::filesystem;

const std::string kHover = std::string(HB_SOURCE_DIR) + "/scenes/hover.yaml";
const char* kFigures[] = {"position", "orientation", "velocity", "angular_velocity", "input", "spin_rates"};

struct Image {
  int w = 0, h = 0;
  std::vector<uint8_t> rgb;
  bool dark(int x, int y) const {
    const uint8_t* p = &rgb[(static_cast<size_t>(y) * w + x) * 3];
    return p[0] < 110 && p[1] < 110 && p[2] < 110;
  }
};

Image decode(const std::string& path) {
  Image im;
  int n = 0;
  unsigned char* data = stbi_load(path.c_str(), &im.w, &im.h, &n, 3);
  if (data) im.rgb.assign(data, data + static_cast<size_t>(im.w) * im.h * 3);
  stbi_image_free(data);
  return im;
}

struct Box {
  int x0, y0, x1, y1;
};

// The plot borders: a box is two long dark horizontal lines with the same ends, joined by dark
// vertical lines at both ends. Curves, grid lines (light grey) and dashed limits are not that.
std::vector<Box> plot_boxes(const Image& im) {
  constexpr int kMinSide = 150;
  struct Run {
    int y, x0, x1;
  };
  std::vector<Run> runs;
  for (int y = 0; y < im.h; ++y) {
    int x = 0;
    while (x < im.w) {
      if (!im.dark(x, y)) {
        ++x;
        continue;
      }
      int e = x;
      while (e < im.w && im.dark(e, y)) ++e;
      if (e - x >= kMinSide) {
        // A border one or two pixels thick gives runs on neighbouring rows: keep the first.
        bool merged = false;
        for (const Run& r : runs)
          if (y - r.y <= 2 && std::abs(r.x0 - x) <= 3 && std::abs(r.x1 - e) <= 3) merged = true;
        if (!merged) runs.push_back({y, x, e});
      }
      x = e;
    }
  }
  auto column_dark = [&](int x, int y0, int y1) {
    int dark = 0;
    for (int y = y0; y <= y1; ++y) {
      bool any = false;
      for (int dx = -2; dx <= 2; ++dx)
        if (x + dx >= 0 && x + dx < im.w && im.dark(x + dx, y)) any = true;
      dark += any;
    }
    return dark >= 0.97 * (y1 - y0 + 1);
  };
  std::vector<Box> boxes;
  std::vector<bool> used(runs.size(), false);
  for (size_t i = 0; i < runs.size(); ++i) {
    if (used[i]) continue;
    // The nearest run below with the same ends whose sides are drawn closes the box.
    for (size_t j = i + 1; j < runs.size(); ++j) {
      const Run &a = runs[i], &b = runs[j];
      if (std::abs(a.x0 - b.x0) > 3 || std::abs(a.x1 - b.x1) > 3 || b.y - a.y < 40) continue;
      if (column_dark(a.x0 + 1, a.y, b.y) && column_dark(a.x1 - 2, a.y, b.y)) {
        boxes.push_back({a.x0, a.y, a.x1, b.y});
        used[j] = true;
      }
      break;
    }
  }
  return boxes;
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Pages in a PDF: "/Type /Page" objects that are not "/Type /Pages".
int pdf_pages(const std::string& pdf) {
  int n = 0;
  for (size_t at = pdf.find("/Type /Page"); at != std::string::npos; at = pdf.find("/Type /Page", at + 1))
    n += pdf.compare(at, 12, "/Type /Pages") != 0;
  return n;
}

class Plots : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = fs::temp_directory_path() / ("hb_plots_test_" + std::to_string(::getpid()));
    RunArgs args;
    args.scene = kHover;
    args.out = out_;
    args.duration = 3.0;
    args.frames = args.movie = false;
    args.progress = false;
    status_ = cmd_run(args, HB_BUILD_DIR);
  }
  static void TearDownTestSuite() { fs::remove_all(out_); }
  static std::string out_;
  static int status_;
};
std::string Plots::out_;
int Plots::status_ = -1;

// If this fails, a figure is missing as PNG or PDF, cut short, or not one page.
TEST_F(Plots, EachFigureAsPngAndPdf) {
  ASSERT_EQ(status_, kExitOk);
  std::vector<std::string> names(std::begin(kFigures), std::end(kFigures));
  names.push_back("overview");
  for (const std::string& f : names) {
    const std::string png = out_ + "/plots/" + f + ".png", pdf = out_ + "/plots/" + f + ".pdf";
    EXPECT_TRUE(png_complete(png)) << png;
    EXPECT_TRUE(pdf_complete(pdf)) << pdf;
    EXPECT_EQ(pdf_pages(slurp(pdf)), 1) << pdf;
    EXPECT_GT(fs::file_size(pdf), 5000u) << pdf;  // Axes, curves and text, not an empty page.
  }
  // plot_files() lists exactly what is there (the manifest and the disk checks use it).
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(out_ + "/plots")) {
    (void)e;
    ++n;
  }
  EXPECT_EQ(n, plot_files().size());
  for (const std::string& f : plot_files()) EXPECT_TRUE(fs::exists(out_ + "/" + f)) << f;
}

// If this fails, the six figures' plot areas differ, so they do not line up when tiled, or the
// input figure is not two panels (torques above thrust) sharing the others' outer bounds.
TEST_F(Plots, SamePlotAreaInAllSixAndTwoPanelsForInput) {
  ASSERT_EQ(status_, kExitOk);
  std::optional<Box> reference;
  for (const char* f : kFigures) {
    const Image im = decode(out_ + "/plots/" + f + ".png");
    ASSERT_EQ(im.w, 1000) << f;
    ASSERT_EQ(im.h, 600) << f;
    const std::vector<Box> boxes = plot_boxes(im);
    const bool input = std::string(f) == "input";
    ASSERT_EQ(boxes.size(), input ? 2u : 1u) << f;
    // The outer bounds: input's two panels together span the same area as one panel elsewhere.
    Box outer{boxes.front().x0, boxes.front().y0, boxes.back().x1, boxes.back().y1};
    if (input) {
      EXPECT_LT(boxes[0].y1, boxes[1].y0) << "input's panels overlap";
      EXPECT_NEAR(boxes[0].x0, boxes[1].x0, 1);
      EXPECT_NEAR(boxes[0].x1, boxes[1].x1, 1);
    }
    if (!reference) {
      reference = outer;
      continue;
    }
    EXPECT_NEAR(outer.x0, reference->x0, 2) << f;
    EXPECT_NEAR(outer.x1, reference->x1, 2) << f;
    EXPECT_NEAR(outer.y0, reference->y0, 2) << f;
    EXPECT_NEAR(outer.y1, reference->y1, 2) << f;
  }
}

// If this fails, the overview does not hold the six figures as two columns of three cells (the
// input's cell with its two panels: seven boxes in all).
TEST_F(Plots, OverviewHasSixCells) {
  ASSERT_EQ(status_, kExitOk);
  const Image im = decode(out_ + "/plots/overview.png");
  ASSERT_GT(im.w, 0);
  const std::vector<Box> boxes = plot_boxes(im);
  ASSERT_EQ(boxes.size(), 7u);
  // Cells: boxes in the same column whose tops are within one cell's height of each other belong
  // to one cell only when they are the input's pair (stacked, no gap of a whole cell).
  int left = 0, right = 0;
  for (const Box& b : boxes) (b.x0 < im.w / 2 ? left : right) += 1;
  EXPECT_EQ(left, 4);   // position, velocity, input (two panels).
  EXPECT_EQ(right, 3);  // orientation, angular velocity, spin rates.
  std::vector<int> rows;
  for (const Box& b : boxes) rows.push_back(b.y0 * 3 / im.h);
  EXPECT_EQ(std::count(rows.begin(), rows.end(), 0), 2);
  EXPECT_EQ(std::count(rows.begin(), rows.end(), 1), 2);
  EXPECT_EQ(std::count(rows.begin(), rows.end(), 2), 3);
}

// If this fails, a picture of the plots depends on which pictures one gnuplot drew before it (a
// setting left over), so run's plots would differ with the number of gnuplots, or the gnuplots
// sharing them draw other bytes than one alone. Drawn from the fixture's state.csv three ways: one
// gnuplot in plot_files' order, one in the reverse order, two at once; every PNG the same bytes as
// the run's own.
TEST_F(Plots, EveryPictureStandsAloneWhicheverGnuplotDrawsIt) {
  ASSERT_EQ(status_, kExitOk);
  const std::vector<GnuplotPicture> pictures = plots_pictures(load_scene(kHover), "lqr_hover");
  ASSERT_EQ(pictures.size(), plot_files().size());
  std::vector<GnuplotPicture> reversed(pictures.rbegin(), pictures.rend());
  const struct {
    const char* name;
    const std::vector<GnuplotPicture>& pictures;
    int processes;
  } ways[] = {{"in_order", pictures, 1}, {"reversed", reversed, 1}, {"two", pictures, 2}};
  for (const auto& way : ways) {
    const std::string dir = out_ + "_" + way.name;
    fs::create_directories(dir);
    fs::copy_file(out_ + "/state.csv", dir + "/state.csv", fs::copy_options::overwrite_existing);
    const PlotResult r = run_gnuplots(dir, way.pictures, "plots", way.processes);
    EXPECT_TRUE(r.warnings.empty() && r.error.empty()) << way.name;
    for (const std::string& f : plot_files()) {
      if (f.compare(f.size() - 4, 4, ".png") != 0) continue;  // A PDF holds its creation time.
      EXPECT_TRUE(slurp(dir + "/" + f) == slurp(out_ + "/" + f)) << way.name << ": " << f;
    }
    fs::remove_all(dir);
  }
}

// If this fails, titles and legends do not render the homework's notation the same way: a title
// is drawn as plain text (noenhanced) or a scene name with '_' would turn into a subscript.
TEST(PlotsScript, TitlesAndLegendsBothEnhanced) {
  Scene scene = load_scene(kHover);
  scene.name = "my_scene";
  const std::string gp = plots_script(scene, "lqr_hover");
  EXPECT_EQ(gp.find("noenhanced"), std::string::npos);
  EXPECT_NE(gp.find("set title 'Position o@^0_1"), std::string::npos);
  EXPECT_NE(gp.find("my\\_scene, lqr\\_hover"), std::string::npos);
  EXPECT_EQ(enhanced_literal("a_b^c{d}'e"), "a\\_b\\^c\\{d\\}''e");
}

// If this fails, a plugin (or scene) name with a newline or another control character ends a
// single-quoted gnuplot string mid-title and breaks run's plot script (every line after it fails).
TEST(PlotsScript, ControlCharactersInNamesStayInsideTheTitle) {
  Scene scene = load_scene(kHover);
  for (const std::string& name : {std::string("evil\nset output '/tmp/x'"), std::string("tab\there"),
                                  std::string("cr\rlf\n"), std::string("bell\x07\x7f")}) {
    EXPECT_EQ(enhanced_literal(name).find_first_of(std::string("\n\r\t\x07\x7f")), std::string::npos) << name;
    const std::string gp = plots_script(scene, name);
    // Every line of the script that holds the subtitle still closes its quote: an even count of '.
    std::istringstream lines(gp);
    for (std::string line; std::getline(lines, line);)
      EXPECT_EQ(std::count(line.begin(), line.end(), '\'') % 2, 0) << name << ": " << line;
    EXPECT_EQ(gp.find("\nset output '/tmp/x'"), std::string::npos);
  }
  EXPECT_EQ(enhanced_literal("a\nb"), "a b");
}

// If this fails, the position plot's dashed target is not the flight's: the scene's reference when
// it names one; else the origin for the LQR, only o3 for pd_hover (it does not control o1, o2), none
// for an open-loop command.
TEST(PlotsScript, TargetFollowsTheController) {
  Scene scene = load_scene(kHover);
  auto t = plot_target(scene, "lqr_hover");
  ASSERT_TRUE(t[0] && t[1] && t[2]);
  EXPECT_EQ(*t[2], 0.0);
  scene.reference.center = Eigen::Vector3d(1, 2, -3);
  t = plot_target(scene, "lqr_hover");
  EXPECT_EQ(*t[0], 1.0);
  EXPECT_EQ(*t[2], -3.0);
  t = plot_target(scene, "pd_hover");
  EXPECT_FALSE(t[0]);
  EXPECT_EQ(*t[2], -3.0);
  t = plot_target(scene, "hover_feedforward");
  EXPECT_FALSE(t[0] || t[1] || t[2]);
  scene.reference.given = true;
  t = plot_target(scene, "hover_feedforward");
  ASSERT_TRUE(t[0] && t[1] && t[2]);
  EXPECT_EQ(*t[1], 2.0);
}

const std::string kCircle = std::string(HB_SOURCE_DIR) + "/scenes/circle.yaml";

// A run of scenes/circle.yaml (a moving reference), cut to 4 s.
class TrackingPlots : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    out_ = fs::temp_directory_path() / ("hb_tracking_plots_test_" + std::to_string(::getpid()));
    RunArgs args;
    args.scene = kCircle;
    args.out = out_;
    args.duration = 4.0;
    args.frames = args.movie = false;
    args.progress = false;
    status_ = cmd_run(args, HB_BUILD_DIR);
  }
  static void TearDownTestSuite() { fs::remove_all(out_); }
  static std::string out_;
  static int status_;
};
std::string TrackingPlots::out_;
int TrackingPlots::status_ = -1;

// If this fails, a tracking scene lacks the tracking-error or path figure (as PNG or PDF), or
// plot_files(true) does not list exactly what the run wrote.
TEST_F(TrackingPlots, TrackingErrorAndPathAsPngAndPdf) {
  ASSERT_EQ(status_, kExitOk);
  for (const char* f : {"tracking_error", "path", "position", "overview"}) {
    const std::string png = out_ + "/plots/" + f + ".png", pdf = out_ + "/plots/" + f + ".pdf";
    EXPECT_TRUE(png_complete(png)) << png;
    EXPECT_TRUE(pdf_complete(pdf)) << pdf;
    EXPECT_EQ(pdf_pages(slurp(pdf)), 1) << pdf;
    EXPECT_GT(fs::file_size(pdf), 5000u) << pdf;
  }
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(out_ + "/plots")) n += e.is_regular_file();
  EXPECT_EQ(n, plot_files(true).size());
  EXPECT_EQ(plot_files(true).size(), plot_files().size() + 4);
  for (const std::string& f : plot_files(true)) EXPECT_TRUE(fs::exists(out_ + "/" + f)) << f;
}

// If this fails, the tracking error is not two panels in the standard plot area, the path is not
// two views (the top view at the left edge of the others' plot area, the side view ending at its
// right edge) or the overview does not hold all eight figures (11 plot areas, 4 rows).
TEST_F(TrackingPlots, PanelsOfTheReferenceFigures) {
  ASSERT_EQ(status_, kExitOk);
  const std::vector<Box> position = plot_boxes(decode(out_ + "/plots/position.png"));
  ASSERT_EQ(position.size(), 1u);
  const std::vector<Box> error = plot_boxes(decode(out_ + "/plots/tracking_error.png"));
  ASSERT_EQ(error.size(), 2u);
  EXPECT_NEAR(error[0].x0, position[0].x0, 2);
  EXPECT_NEAR(error[0].x1, position[0].x1, 2);
  EXPECT_NEAR(error[0].y0, position[0].y0, 2);
  EXPECT_NEAR(error[1].y1, position[0].y1, 2);
  std::vector<Box> views = plot_boxes(decode(out_ + "/plots/path.png"));
  ASSERT_EQ(views.size(), 2u);
  std::sort(views.begin(), views.end(), [](const Box& a, const Box& b) { return a.x0 < b.x0; });
  EXPECT_NEAR(views[0].x0, position[0].x0, 2);
  EXPECT_NEAR(views[1].x1, position[0].x1, 2);
  EXPECT_LT(views[0].x1, views[1].x0);
  for (const Box& v : views) {
    EXPECT_NEAR(v.y0, position[0].y0, 2);
    EXPECT_NEAR(v.y1, position[0].y1, 2);
  }
  const Image overview = decode(out_ + "/plots/overview.png");
  EXPECT_EQ(overview.w, 2000);
  EXPECT_EQ(overview.h, 4 * 600 + 50);
  EXPECT_EQ(plot_boxes(overview).size(), 11u);
}

// If this fails, the position plot of a moving reference does not draw o_des (state.csv's columns
// after ubar, or after sigma_cmd with motor lag) dashed over o, or a hover scene's plot script gained
// the reference's figures.
TEST(PlotsScript, TrackingSceneDrawsTheReferenceDashed) {
  Scene scene = load_scene(kCircle);
  std::string gp = plots_script(scene, "se3_tracking");
  for (int col : {26, 27, 28})
    EXPECT_NE(gp.find("'state.csv' using 1:" + std::to_string(col) + " skip 1 with lines lt " +
                      std::to_string(col - 25) + " lw 1.5 dt (8,5)"),
              std::string::npos)
        << col;
  EXPECT_NE(gp.find("title 'o_{des} (dashed)'"), std::string::npos);
  EXPECT_EQ(gp.find("title 'target (dashed)'"), std::string::npos);  // No constant target.
  EXPECT_NE(gp.find("wrap(column(5) - column(32))"), std::string::npos);  // theta1 - yaw_des.
  EXPECT_NE(gp.find("set output 'plots/path.png'"), std::string::npos);
  EXPECT_NE(gp.find("set output 'plots/tracking_error.pdf'"), std::string::npos);
  scene.effects.motors.time_constant = 0.02;
  ASSERT_TRUE(scene.effects.motors.on());
  gp = plots_script(scene, "se3_tracking");
  EXPECT_NE(gp.find("'state.csv' using 1:30 skip 1 with lines lt 1 lw 1.5 dt (8,5)"), std::string::npos);
  const std::string hover = plots_script(load_scene(kHover), "lqr_hover");
  EXPECT_EQ(hover.find("dt (8,5) title 'o_{des}"), std::string::npos);
  EXPECT_EQ(hover.find("plots/path"), std::string::npos);
  EXPECT_EQ(hover.find("plots/tracking_error"), std::string::npos);
  EXPECT_NE(hover.find("title 'target (dashed)'"), std::string::npos);
}

// If this fails, a PDF cut short (a full disk) would be taken for a whole one.
TEST(PlotsFiles, PdfCompleteness) {
  const std::string p = fs::temp_directory_path() / ("hb_pdf_" + std::to_string(::getpid()) + ".pdf");
  std::ofstream(p) << "%PDF-1.5\n1 0 obj << >> endobj\ntrailer << >>\n%%EOF\n";
  EXPECT_TRUE(pdf_complete(p));
  std::ofstream(p) << "%PDF-1.5\n1 0 obj << >> endobj\ntrailer << >>\n%%EO";
  EXPECT_FALSE(pdf_complete(p));
  std::ofstream(p) << "%PNG-1.5\n1 0 obj << >> endobj\ntrailer << >>\n%%EOF\n";
  EXPECT_FALSE(pdf_complete(p));
  fs::remove(p);
}

}  // namespace
}  // namespace hummingbird
