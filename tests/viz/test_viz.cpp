// Tests of the headless renderer, the PNG codec, the plots and the viewer's scene data.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "poegrasp/core/error.hpp"
#include "poegrasp/viz/image.hpp"
#include "poegrasp/viz/plots.hpp"
#include "poegrasp/viz/raster.hpp"
#include "poegrasp/viz/scene_render.hpp"
#include "poegrasp/viz/viewer.hpp"
#include "viz_fixture.hpp"

using namespace poegrasp;
using namespace poegrasp::viz;

namespace {

const viztest::VizFixture& fixture() {
  static const viztest::VizFixture f = viztest::makeVizFixture();
  return f;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

}  // namespace

TEST(Png, RoundTripsEveryPixel) {
  Image img(37, 23);
  Rng rng(7);
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      img.set(x, y, {static_cast<std::uint8_t>(rng.index(256)), static_cast<std::uint8_t>(rng.index(256)),
                     static_cast<std::uint8_t>(x * 7)});
  const Image back = decodePng(encodePng(img));
  ASSERT_EQ(back.width(), 37);
  ASSERT_EQ(back.height(), 23);
  EXPECT_EQ(back.rgb(), img.rgb());
}

TEST(Png, RejectsWhatIsNotAPng) {
  EXPECT_NE(errorOf([] { decodePng("hello world", "x.png"); }).find("x.png: not a PNG this reader supports: no PNG signature"),
            std::string::npos);
  std::string png = encodePng(Image(4, 4));
  png.resize(png.size() - 20);
  EXPECT_NE(errorOf([&] { decodePng(png, "cut.png"); }).find("cut.png"), std::string::npos);
}

TEST(Font, GlyphsStayInTheirCell) {
  Image img(40, 20);
  drawText(img, 6, 0, "H", palette::kText);  // second cell
  int inside = 0, outside = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      if (img.at(x, y) == palette::kText) (x >= 6 && x < 12 && y < kGlyphHeight ? inside : outside)++;
  EXPECT_EQ(outside, 0);
  EXPECT_EQ(inside, 7 + 7 + 3);  // H: two full columns and a three-pixel bar
  EXPECT_EQ(textWidth("abc", 2), 36);
}

TEST(Camera, LookAtPutsTheTargetAtTheCentreAndUpUpwards) {
  const Camera c = Camera::lookAt(Vec3(1, 0, 0.5), Vec3(0, 0, 0.5), Vec3::UnitZ(), 640, 480, 0.8);
  Eigen::Vector2d px;
  ASSERT_TRUE(c.project(Vec3(0, 0, 0.5), px));
  EXPECT_NEAR(px.x(), 319.5, 1e-9);
  EXPECT_NEAR(px.y(), 239.5, 1e-9);
  ASSERT_TRUE(c.project(Vec3(0, 0, 0.6), px));
  EXPECT_LT(px.y(), 239.5);  // higher in the world is higher in the picture
  ASSERT_TRUE(c.project(Vec3(0, 0.1, 0.5), px));
  EXPECT_GT(px.x(), 319.5);  // seen from +x looking at -x, +y is on the right
  EXPECT_FALSE(c.project(Vec3(2, 0, 0.5), px));  // behind the camera
  EXPECT_NE(errorOf([] { Camera::lookAt(Vec3(0, 0, 1), Vec3(0, 0, 0), Vec3::UnitZ(), 10, 10, 1); }).find("parallel"),
            std::string::npos);
}

TEST(Raster, NearerTriangleWins) {
  Canvas c(Camera::lookAt(Vec3(0, 0, 1), Vec3::Zero(), Vec3::UnitX(), 64, 64, 1.0));
  c.lighting = false;
  c.triangle({-1, -1, 0}, {1, -1, 0}, {0, 1, 0}, {255, 0, 0}, Layer::Mesh);
  c.triangle({-1, -1, 0.1}, {1, -1, 0.1}, {0, 1, 0.1}, {0, 0, 255}, Layer::Hand);  // nearer
  c.triangle({-1, -1, -0.1}, {1, -1, -0.1}, {0, 1, -0.1}, {0, 255, 0}, Layer::Cloud);  // farther, drawn last
  EXPECT_EQ(c.image().at(32, 32), (Color{0, 0, 255}));
  EXPECT_EQ(c.layer(32, 32), Layer::Hand);
  EXPECT_NEAR(c.depth(32, 32), 0.9, 1e-9);
}

// The test the issue asks for: hand pixels are where forward kinematics puts the hand.
TEST(Render, HandPixelsAreWhereForwardKinematicsSays) {
  const auto& f = fixture();
  const Hand& hand = *f.hand;
  PictureOptions o;
  o.width = 640;
  o.height = 480;
  o.lighting = false;  // exact colours
  o.table = false;
  o.ghost = false;
  o.approach = false;
  const SceneContent empty;
  for (const View view : {View::Iso, View::Front, View::Top}) {
    o.view = view;
    for (const PlannedGrasp& g : f.grasps.grasps) {
      const Camera cam = viewCamera(sceneBounds(empty, hand, {g}, false), view, o.width, o.height);
      const Canvas canvas = renderGrasp(empty, hand, g, cam, o);
      const std::vector<Pose> links = handLinkPoses(hand, g.grasp.wrist, g.grasp.joints);
      int found = 0, tips = 0;
      for (int fi = 0; fi < static_cast<int>(hand.description().frames.size()); ++fi) {
        if (hand.description().frames[fi].name.find("tip") == std::string::npos) continue;
        ++tips;
        Eigen::Vector2d px;
        ASSERT_TRUE(cam.project(hand.framePose(links, fi).p, px));
        const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
        bool hit = false;
        // Within 2 px: the tip point sits on the fingertip's surface, where rounding can fall outside.
        for (int dy = -2; dy <= 2 && !hit; ++dy)
          for (int dx = -2; dx <= 2 && !hit; ++dx)
            hit = canvas.image().inside(u + dx, v + dy) && canvas.image().at(u + dx, v + dy) == palette::kHand &&
                  canvas.layer(u + dx, v + dy) == Layer::Hand;
        found += hit;
      }
      EXPECT_EQ(tips, 5);
      // A fingertip can hide behind the palm from some directions; never more than one.
      EXPECT_GE(found, tips - 1) << "view " << static_cast<int>(view) << " grasp " << g.type_name;
      EXPECT_EQ(canvas.image().at(2, 2), palette::kBackground);
      EXPECT_EQ(canvas.layer(2, 2), Layer::Background);

      // The silhouette's bounding box is the projection of the link geometry's vertices.
      Eigen::AlignedBox2d expected, drawn;
      for (std::size_t l = 0; l < links.size(); ++l)
        for (const auto& piece : hand.description().links[l].collision)
          for (const auto& vtx : piece.vertices) {
            Eigen::Vector2d px;
            ASSERT_TRUE(cam.project(links[l].transform(vtx), px));
            expected.extend(px);
          }
      for (int y = 0; y < o.height; ++y)
        for (int x = 0; x < o.width; ++x)
          if (canvas.layer(x, y) == Layer::Hand) drawn.extend(Eigen::Vector2d(x, y));
      ASSERT_FALSE(drawn.isEmpty());
      EXPECT_NEAR(drawn.min().x(), expected.min().x(), 1.5);
      EXPECT_NEAR(drawn.min().y(), expected.min().y(), 1.5);
      EXPECT_NEAR(drawn.max().x(), expected.max().x(), 1.5);
      EXPECT_NEAR(drawn.max().y(), expected.max().y(), 1.5);
    }
  }
}

TEST(Render, SceneShowsCloudMeshGhostAndPath) {
  const auto& f = fixture();
  SceneContent scene;
  scene.cloud = f.scan.cloud.points;
  scene.mesh = f.scan.world_mesh;
  PictureOptions o;
  o.width = 400;
  o.height = 300;
  const PlannedGrasp& g = f.grasps.grasps[0];
  const Camera cam = viewCamera(sceneBounds(scene, *f.hand, {g}, true), View::Iso, o.width, o.height);
  const Canvas c = renderGrasp(scene, *f.hand, g, cam, o);
  std::map<Layer, int> counts;
  for (int y = 0; y < o.height; ++y)
    for (int x = 0; x < o.width; ++x) counts[c.layer(x, y)]++;
  for (Layer l : {Layer::Table, Layer::Cloud, Layer::Mesh, Layer::Hand, Layer::GhostHand, Layer::Overlay})
    EXPECT_GT(counts[l], 20) << "layer " << static_cast<int>(l);
}

TEST(Render, GridHasOnePanelPerGraspWithCaptions) {
  const auto& f = fixture();
  PictureOptions o;
  o.width = 200;
  o.height = 150;
  const Image img = renderGraspGrid({}, *f.hand, f.grasps.grasps, {1, 2}, o, 2);
  EXPECT_EQ(img.width(), 2 * 200 + 2);
  EXPECT_EQ(img.height(), 150 + 2 * kGlyphHeight + 8);
  int text = 0;
  for (int y = 0; y < 2 * kGlyphHeight + 8; ++y)
    for (int x = 202; x < 402; ++x) text += img.at(x, y) == palette::kText;
  EXPECT_GT(text, 50);  // "#2 side  log||L|| -55.50" in the second panel's caption
  EXPECT_EQ(graspCaption(f.grasps.grasps[1], 2), "#2 side  log||L|| -55.50");
  EXPECT_NE(errorOf([] { parseView("back"); }).find("'back' is not one of front, top, side, iso"), std::string::npos);
}

TEST(Plots, ConfigurationPcaFindsTheSpreadAxis) {
  ModelFile m;
  for (int t = 0; t < 2; ++t) {
    GraspTypeModel type;
    type.name = t == 0 ? "a" : "b";
    std::vector<Eigen::VectorXd> k;
    std::vector<double> w;
    for (int i = 0; i < 21; ++i) {
      Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
      q[2] = (i - 10) * 0.05;        // the large spread: joint 2
      q[1] = t == 0 ? 0.02 : -0.02;  // a small one: joint 1
      k.push_back(q);
      w.push_back(1.0);
    }
    type.configuration = ConfigurationModel(k, w, 0.01, k[10]);
    m.types.push_back(type);
  }
  const ConfigurationProjection p = configurationProjection(m);
  EXPECT_NEAR(std::abs(p.axes(2, 0)), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(p.axes(1, 1)), 1.0, 1e-9);
  EXPECT_NEAR(p.variances[1], 0.0004, 1e-9);
  const Image img = plotConfigurations(m, &fixture().grasps);  // joint counts differ: grasps skipped, no throw
  int a = 0, b = 0;
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x) {
      a += img.at(x, y) == palette::category(0);
      b += img.at(x, y) == palette::category(1);
    }
  EXPECT_GT(a, 20);
  EXPECT_GT(b, 20);
  EXPECT_NE(errorOf([] { configurationProjection(ModelFile{}); }).find("no grasp types"), std::string::npos);
}

TEST(Viewer, SceneJsonCarriesForwardKinematicsOfEveryGraspAndWaypoint) {
  const auto& f = fixture();
  ViewerInput in;
  in.cloud = f.scan.cloud.points;
  in.mesh = f.scan.world_mesh;
  ViewerLimits lim;
  lim.max_points = 1000;
  lim.max_triangles = 2000;
  const auto j = nlohmann::json::parse(viewerSceneJson(f.grasps, *f.hand, in, lim));
  ASSERT_EQ(j["grasps"].size(), 2u);
  const auto& d = f.hand->description();
  ASSERT_EQ(j["hand"]["links"].size(), static_cast<std::size_t>(d.numLinks()));
  EXPECT_LE(j["cloud"]["points"].size(), 3u * 1000);
  EXPECT_GT(j["cloud"]["points"].size(), 3u * 500);
  EXPECT_LE(j["mesh"]["triangles"].size(), 3u * 2000);
  EXPECT_GT(j["mesh"]["triangles"].size(), 3u * 100);
  for (std::size_t gi = 0; gi < 2; ++gi) {
    const PlannedGrasp& g = f.grasps.grasps[gi];
    const auto& e = j["grasps"][gi];
    EXPECT_EQ(e["rank"], gi + 1);
    EXPECT_EQ(e["type"], g.type_name);
    EXPECT_NEAR(e["terms"]["log_contact"].get<double>(), g.grasp.log_contact, 1e-4);
    ASSERT_EQ(e["approach"].size(), g.approach.size());
    const std::vector<Pose> fk = handLinkPoses(*f.hand, g.grasp.wrist, g.grasp.joints);
    for (std::size_t l = 0; l < fk.size(); ++l) {
      const auto& a = e["links"][l];
      EXPECT_NEAR((Vec3(a[0], a[1], a[2]) - fk[l].p).norm(), 0.0, 2e-5);  // rounded to 10 um
      EXPECT_NEAR(quatAngle(Quat(a[3].get<double>(), a[4], a[5], a[6]).normalized(), fk[l].q), 0.0, 1e-4);
    }
    const std::vector<Pose> pre = handLinkPoses(*f.hand, g.approach[0].wrist, g.approach[0].joints);
    EXPECT_NEAR(e["approach"][0]["links"][0][0].get<double>(), pre[0].p.x(), 1e-5);
  }
}

TEST(Viewer, PageInlinesEverythingAndCannotBeClosedEarly) {
  const std::string html = viewerHtml(R"({"title":"</script><b>"})", "var s = '</script>';", "a <b> & c");
  std::size_t n = 0;
  for (std::size_t p = 0; (p = html.find("</script>", p)) != std::string::npos; ++p) ++n;
  EXPECT_EQ(n, 2u);  // only the two closing tags
  EXPECT_NE(html.find("\\u003c/script>\\u003cb>"), std::string::npos);
  EXPECT_NE(html.find("<title>a &lt;b&gt; &amp; c</title>"), std::string::npos);
  EXPECT_EQ(html.find("src="), std::string::npos);  // nothing loaded from elsewhere
  EXPECT_NE(errorOf([] { loadViewerBundle("/nonexistent/bundle.js"); }).find("build it with scripts/build-viewer"),
            std::string::npos);
}

TEST(Viewer, CapTrianglesSimplifiesOnlyWhenNeeded) {
  const TriangleMesh m = makeProceduralObject("sphere").mesh;
  EXPECT_EQ(capTriangles(m, m.triangles.size()).triangles.size(), m.triangles.size());
  const TriangleMesh c = capTriangles(m, 500);
  EXPECT_LE(c.triangles.size(), 500u);
  EXPECT_GT(c.triangles.size(), 50u);
  // Still the same object: its bounds barely move.
  EXPECT_NEAR((c.bounds().min() - m.bounds().min()).norm(), 0.0, 0.01);
}
