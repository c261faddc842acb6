// Writes the visualisation test inputs into a folder (used by the browser test and the docs):
//   make_viz_fixture DIR  ->  DIR/grasps.json, DIR/cloud.pcd
#include <cstdio>
#include <exception>

#include "viz_fixture.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_viz_fixture DIR\n");
    return 2;
  }
  try {
    poegrasp::viztest::writeVizFixture(poegrasp::viztest::makeVizFixture(), argv[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_viz_fixture: %s\n", e.what());
    return 1;
  }
  return 0;
}
