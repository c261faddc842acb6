// The non-virtual helpers of the Hand interface.
#include "poegrasp/hand/hand.hpp"

#include "poegrasp/core/error.hpp"

namespace poegrasp {

namespace {
template <class T>
int indexByName(const std::vector<T>& items, const std::string& name) {
  for (size_t i = 0; i < items.size(); ++i)
    if (items[i].name == name) return static_cast<int>(i);
  return -1;
}
}  // namespace

int HandDescription::linkIndex(const std::string& name) const { return indexByName(links, name); }
int HandDescription::jointIndex(const std::string& name) const { return indexByName(joints, name); }
int HandDescription::frameIndex(const std::string& name) const { return indexByName(frames, name); }

Eigen::VectorXd HandDescription::lowerLimits() const {
  Eigen::VectorXd v(numJoints());
  for (int i = 0; i < numJoints(); ++i) v[i] = joints[i].lower;
  return v;
}

Eigen::VectorXd HandDescription::upperLimits() const {
  Eigen::VectorXd v(numJoints());
  for (int i = 0; i < numJoints(); ++i) v[i] = joints[i].upper;
  return v;
}

void Hand::forwardKinematicsBatch(const std::vector<Pose>& wrists, const Eigen::MatrixXd& joints,
                                  std::vector<Pose>& out) const {
  const auto& d = description();
  const size_t n = wrists.size();
  if (joints.cols() != static_cast<Eigen::Index>(n) || joints.rows() != d.numJoints())
    throw InputError("forwardKinematicsBatch: joints must be " + std::to_string(d.numJoints()) + " x " +
                     std::to_string(n) + " (one column per wrist), got " + std::to_string(joints.rows()) +
                     " x " + std::to_string(joints.cols()));
  const size_t nl = static_cast<size_t>(d.numLinks());
  out.resize(n * nl);
  std::vector<Pose> one;
  for (size_t c = 0; c < n; ++c) {
    forwardKinematics(wrists[c], joints.col(static_cast<Eigen::Index>(c)), one);
    std::copy(one.begin(), one.end(), out.begin() + static_cast<std::ptrdiff_t>(c * nl));
  }
}

Pose Hand::framePose(const std::vector<Pose>& link_poses, int frame_index) const {
  const auto& d = description();
  if (frame_index < 0 || frame_index >= static_cast<int>(d.frames.size()))
    throw InputError("framePose: frame index " + std::to_string(frame_index) + " out of range (hand has " +
                     std::to_string(d.frames.size()) + " frames)");
  if (link_poses.size() != static_cast<size_t>(d.numLinks()))
    throw InputError("framePose: expected " + std::to_string(d.numLinks()) + " link poses, got " +
                     std::to_string(link_poses.size()));
  const HandFrame& f = d.frames[frame_index];
  return link_poses[f.link] * f.offset;
}

}  // namespace poegrasp
