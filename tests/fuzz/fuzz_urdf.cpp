// URDF hand loader from text; mesh references resolve against the shipped gripper directory,
// so a seed can load the real hand and mutations reach the kinematics and mesh checks.
#include "fuzz_util.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
POEGRASP_FUZZ_QUIET_INIT
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    poegrasp::UrdfHand::fromString(xml, POEGRASP_SOURCE_DIR "/hands/gripper", {}, "fuzz.urdf");
  } catch (const poegrasp::InputError&) {
  }
  return 0;
}
