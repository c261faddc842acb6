// A grasp candidate h = (h_w, h_c) of one grasp type with the terms of its likelihood.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <limits>

#include "poegrasp/math/pose.hpp"

namespace poegrasp {

struct Grasp {
  int type = 0;             ///< index into the model's grasp types
  Pose wrist;               ///< h_w, the hand (wrist) frame in the world
  Eigen::VectorXd joints;   ///< h_c, clamped and coupled
  std::uint64_t id = 0;     ///< stable candidate id: its random stream, independent of threads
  int seed_link = -1;       ///< the link whose query density seeded it (Sec. 4.2)
  // log terms (natural log); -inf means not evaluated.
  double log_contact = -std::numeric_limits<double>::infinity();        ///< log L_Q (Eq. 23)
  double log_configuration = -std::numeric_limits<double>::infinity();  ///< log L_C (Eq. 16)
  double log_collision = 0.0;                                            ///< log L_W (Eq. 24-25)
  double log_likelihood = -std::numeric_limits<double>::infinity();     ///< log L^g = L_C L_Q (Eq. 23)
  double log_normalised = -std::numeric_limits<double>::infinity();     ///< log ||L^g|| (Eq. 26)
  bool table_collision = false;
};

}  // namespace poegrasp
