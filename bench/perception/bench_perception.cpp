// poegrasp_bench_perception [OBJECT_DIR] [--repeats N]
// Times the simulated camera (1 and 7 views) and surface features on the 7-view scan (median of
// N runs, default 5), and prints the fraction of the surface covered by 1 vs 7 views (within 3 mm).
#include <algorithm>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/features/surface_features.hpp"
#include "poegrasp/objects/object_model.hpp"

using namespace poegrasp;

template <class F>
static double medianSeconds(int n, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < n; ++i) {
    const auto a = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

int main(int argc, char** argv) {
  std::string dir = std::string(POEGRASP_SHARED_DIR) + "/data/objects/ycb/025_mug";
  int repeats = 5;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--repeats") && i + 1 < argc) repeats = std::max(1, std::atoi(argv[++i]));
    else dir = argv[i];
  }
  try {
    const ObjectModel obj = loadObjectDir(dir);
    ScanOptions o1, o7;
    o7.views = 7;
    ScanResult s1, s7;
    const double t1 = medianSeconds(repeats, [&] { s1 = scanMesh(obj.mesh, 0.0, o1, 1); });
    const double t7 = medianSeconds(repeats, [&] { s7 = scanMesh(obj.mesh, 0.0, o7, 1); });
    // One 640x480 render alone, one core (the camera's own cost, without normals).
    const MeshRaycaster scene(s7.world_mesh);
    const double tr = medianSeconds(repeats, [&] { (void)renderDepth(scene, s7.cameras[3], o7.intrinsics, true, 3.0); });
    FeatureOptions fo;
    FeatureCloud f;
    FeatureStats st;
    const double tf = medianSeconds(repeats, [&] { f = computeFeatures(s7.cloud, fo, 1, &st); });
    fo.threads = 1;
    const double tf1 = medianSeconds(repeats, [&] { (void)computeFeatures(s7.cloud, fo, 1); });
    const double c1 = surfaceCoverage(s1.world_mesh, s1.cloud, 0.003, 50000);
    const double c7 = surfaceCoverage(s7.world_mesh, s7.cloud, 0.003, 50000);
    std::printf("object            %s (%zu triangles)\n", dir.c_str(), obj.mesh.triangles.size());
    std::printf("hardware threads  %u\n", std::thread::hardware_concurrency());
    std::printf("render 640x480    %.4f s (median of %d, all threads)\n", tr, repeats);
    std::printf("scan 1 view       %.4f s, %zu points\n", t1, s1.cloud.size());
    std::printf("scan 7 views      %.4f s, %zu points\n", t7, s7.cloud.size());
    std::printf("features 7 views  %.4f s all threads, %.4f s one thread (%s)\n", tf, tf1, st.brief().c_str());
    std::printf("coverage 3 mm     1 view %.3f, 7 views %.3f\n", c1, c7);
    // Curvature accuracy on shapes of known curvature (7 views, default noise): median over
    // interior points, as the tests check it.
    auto med = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      return v.empty() ? 0.0 : v[v.size() / 2];
    };
    struct Shape {
      const char* name;
      ObjectModel obj;
      double k1, k2;
    };
    for (const Shape& sh : {Shape{"sphere r 0.04", makeSphereObject(0.04, 96), 25, 25},
                            Shape{"cylinder r 0.04", makeCylinderObject(0.04, 0.12), 25, 0},
                            Shape{"slab top (plane)", makeProceduralObject("slab"), 0, 0}}) {
      const FeatureCloud fs = computeFeatures(scanMesh(sh.obj.mesh, 0.0, o7, 4).cloud, FeatureOptions{}, 4);
      std::vector<double> k1, k2;
      for (const auto& s : fs.features) {
        bool in;
        if (sh.k2 == 25) {
          const double nz = (s.p - Vec3(0, 0, 0.04)).normalized().z();
          in = nz > -0.2 && nz < 0.8;
        } else if (sh.k1 == 25) {
          in = s.p.z() > 0.03 && s.p.z() < 0.09 && std::hypot(s.p.x(), s.p.y()) > 0.036;
        } else {
          in = std::abs(s.p.x()) < 0.1 && std::abs(s.p.y()) < 0.1 && s.p.z() > 0.015;
        }
        if (!in) continue;
        k1.push_back(s.r[0]);
        k2.push_back(s.r[1]);
      }
      std::vector<double> e1;
      for (double k : k1) e1.push_back(std::abs(k - sh.k1));
      std::printf("curvature %-17s true (%.0f, %.0f) 1/m: median k1 %.2f, k2 %.2f, median |k1 err| %.2f (%zu pts)\n", sh.name,
                  sh.k1, sh.k2, med(k1), med(k2), med(e1), k1.size());
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "poegrasp_bench_perception: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
