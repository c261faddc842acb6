// Bad URDFs give InputErrors whose message names the file/element and what is wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <unistd.h>

#include "poegrasp/core/error.hpp"
#include "poegrasp/hand/urdf_hand.hpp"

using namespace poegrasp;
namespace fs = std::filesystem;

namespace {

// A one-joint robot; `joint_extra` goes inside the joint element, `link_extra` inside link b.
std::string robot(const std::string& type = "revolute", const std::string& joint_extra = "",
                  const std::string& link_extra = "", const std::string& more = "") {
  return R"(<?xml version="1.0"?><robot name="r"><link name="a"/><link name="b">)" + link_extra +
         R"(</link><joint name="j" type=")" + type +
         R"("><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
         <limit lower="-1" upper="1" effort="1" velocity="1"/>)" + joint_extra + "</joint>" + more + "</robot>";
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("WRONG TYPE: ") + e.what();
  }
  return "NO ERROR";
}

#define EXPECT_MSG(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << (msg)

struct TempDir {
  fs::path dir;
  TempDir() {
    dir = fs::temp_directory_path() / ("poegrasp_hand_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  ~TempDir() { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

}  // namespace

TEST(UrdfErrors, MinimalRobotLoads) {
  auto h = UrdfHand::fromString(robot(), ".");
  EXPECT_EQ(h->description().numJoints(), 1);
  EXPECT_EQ(h->description().numLinks(), 2);  // b has no geometry but is moved by a joint: a link
}

TEST(UrdfErrors, MissingFile) {
  const std::string m = errorOf([] { UrdfHand::fromFile("/nonexistent/hand.urdf"); });
  EXPECT_MSG(m, "hand URDF '/nonexistent/hand.urdf' not found");
}

TEST(UrdfErrors, XmlSyntax) {
  const std::string m = errorOf([] { UrdfHand::fromString("<robot name='r'><link name='a'></robot>", ".", {}, "bad.urdf"); });
  EXPECT_MSG(m, "bad.urdf:1: XML error");
}

TEST(UrdfErrors, NotARobot) {
  const std::string m = errorOf([] { UrdfHand::fromString("<foo/>", ".", {}, "x.urdf"); });
  EXPECT_MSG(m, "x.urdf: not a URDF file (no <robot> element)");
}

TEST(UrdfErrors, UrdfdomMessageIsKept) {
  // Two roots: urdfdom refuses it and says why through console_bridge.
  const std::string m = errorOf([] {
    UrdfHand::fromString(R"(<robot name="r"><link name="a"/><link name="b"/></robot>)", ".", {}, "two.urdf");
  });
  EXPECT_MSG(m, "two.urdf: URDF error: ");
  EXPECT_MSG(m, "root");
}

TEST(UrdfErrors, UnsupportedJointType) {
  const std::string m = errorOf([] { UrdfHand::fromString(robot("continuous"), ".", {}, "c.urdf"); });
  EXPECT_MSG(m, "c.urdf: joint 'j' has unsupported type 'continuous' (supported: revolute, prismatic, fixed)");
}

TEST(UrdfErrors, UnknownMimicJoint) {
  const std::string m = errorOf([] { UrdfHand::fromString(robot("revolute", R"(<mimic joint="nope"/>)"), ".", {}, "m.urdf"); });
  EXPECT_MSG(m, "m.urdf: joint 'j' mimics unknown joint 'nope'");
}

TEST(UrdfErrors, ChainedMimic) {
  const std::string extra = R"(<link name="c"/><joint name="k" type="revolute"><parent link="b"/><child link="c"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j"/></joint>)";
  const std::string m = errorOf([&] {
    UrdfHand::fromString(robot("revolute", R"(<mimic joint="k"/>)", "", extra), ".", {}, "mm.urdf");
  });
  EXPECT_MSG(m, "is itself a mimic joint");
}

TEST(UrdfErrors, BadJointOrder) {
  UrdfHandOptions o;
  o.joint_order = {"zzz"};
  EXPECT_MSG(errorOf([&] { UrdfHand::fromString(robot(), ".", o, "o.urdf"); }),
             "joint_order names 'zzz', which is not a revolute or prismatic joint");
  o.joint_order = {"j", "j"};
  EXPECT_MSG(errorOf([&] { UrdfHand::fromString(robot(), ".", o, "o.urdf"); }), "joint 'j' listed twice");
}

TEST(UrdfErrors, Meshes) {
  TempDir t;
  // An L-shaped prism: its inner corner vertices lie inside the convex hull.
  std::string l = "";
  const double xy[6][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  for (double z : {0.0, 1.0})
    for (auto& p : xy) l += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(z) + "\n";
  // Faces: caps (the CCW ring fanned from its first vertex) and outward side quads.
  l += "f 6 5 4 3 2 1\nf 7 8 9 10 11 12\n";
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    l += "f " + std::to_string(i + 1) + " " + std::to_string(j + 1) + " " + std::to_string(j + 7) + " " +
         std::to_string(i + 7) + "\n";
  }
  t.write("l.obj", l);
  // A cube's corners plus its centre as a vertex (no faces): the centre is inside the hull.
  t.write("dent.obj", "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\nv 0 0 0\n");
  t.write("flat.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  auto withMesh = [](const std::string& f) {
    return robot("revolute", "", R"(<collision><geometry><mesh filename=")" + f + R"("/></geometry></collision>)");
  };
  EXPECT_MSG(errorOf([&] { UrdfHand::fromString(withMesh("l.obj"), t.dir.string(), {}, "l.urdf"); }),
             "l.urdf: link 'b' <collision> 1: mesh '" + (t.dir / "l.obj").string() +
                 "' is not a closed convex mesh (its faces enclose 3.000000 m^3, its convex hull 3.500000 m^3)");
  EXPECT_MSG(errorOf([&] { UrdfHand::fromString(withMesh("dent.obj"), t.dir.string(), {}, "d.urdf"); }),
             "dent.obj' is not convex (vertex (0.000000, 0.000000, 0.000000) lies inside its convex hull)");
  EXPECT_MSG(errorOf([&] { UrdfHand::fromString(withMesh("flat.obj"), t.dir.string(), {}, "f.urdf"); }),
             "flat.obj' is degenerate: convex hull: degenerate, the points are coplanar");
  EXPECT_MSG(errorOf([&] { UrdfHand::fromString(withMesh("missing.obj"), t.dir.string(), {}, "x.urdf"); }),
             "missing.obj' not found");
  EXPECT_MSG(errorOf([&] { UrdfHand::fromString(withMesh("package://foo/a.obj"), t.dir.string(), {}, "x.urdf"); }),
             "package:// paths are not supported");
  // A box mesh through a file loads, scale applied.
  t.write("box.obj", "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n");
  const std::string path = t.write("ok.urdf", robot("revolute", "",
      R"(<collision><geometry><mesh filename="box.obj" scale="0.5 0.5 0.5"/></geometry></collision>)"));
  auto h = UrdfHand::fromFile(path);
  ASSERT_EQ(h->description().links[1].collision.size(), 1u);
  EXPECT_NEAR(h->description().links[1].collision[0].volume(), 1.0, 1e-12);
}

TEST(UrdfErrors, ContactLinks) {
  UrdfHandOptions o;
  o.contact_links = {"b"};
  EXPECT_MSG(errorOf([&] { UrdfHand::fromString(robot(), ".", o, "c.urdf"); }),
             "contact_links names link 'b', which has no collision geometry");
  o.contact_links = {"q"};
  EXPECT_MSG(errorOf([&] { UrdfHand::fromString(robot(), ".", o, "c.urdf"); }), "unknown link 'q'");
}

TEST(UrdfErrors, HandYaml) {
  TempDir t;
  const std::string y = t.write("h.yaml", "poegrasp_config: 1\ncomponents:\n  hand:\n    class: urdf_hand\n    params:\n      urdf: x.urdf\n      colour: red\n");
  EXPECT_MSG(errorOf([&] { loadUrdfHand(y); }), "h.yaml:7: components.hand.params.colour: unknown key");
  const std::string y2 = t.write("h2.yaml", "poegrasp_config: 1\ncomponents:\n  hand:\n    class: urdf_hand\n    params: {}\n");
  EXPECT_MSG(errorOf([&] { loadUrdfHand(y2); }), "components.hand.params.urdf: required");
}
