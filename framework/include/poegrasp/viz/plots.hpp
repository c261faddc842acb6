// Model plots drawn by the rasteriser: scatter plots with axes and labels, the curvature
// distribution of each contact model (the paper's Fig. 6) and the configuration models of all
// grasp types on their first two weighted principal components (Fig. 7).
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "poegrasp/inference/grasp_io.hpp"
#include "poegrasp/learning/grasp_model.hpp"
#include "poegrasp/viz/image.hpp"

namespace poegrasp::viz {

enum class Marker { Square, Cross, Ring };

struct PlotSeries {
  std::string label;  ///< shown in the legend; empty: not listed
  std::vector<Eigen::Vector2d> points;
  std::vector<double> shade;  ///< empty, or per point in [0, 1]: 0 pale, 1 the full colour
  Color color = palette::kText;
  Marker marker = Marker::Square;
  int size = 3;  ///< pixels
};

struct PlotOptions {
  int width = 640, height = 480;
  std::string title, x_label, y_label;
  bool diagonal = false;  ///< draw the line y = x (k1 >= k2 lies below it)
};

/// A scatter plot with ticked axes framing every series (a little margin), a title, axis labels
/// and a legend.
Image scatterPlot(const std::vector<PlotSeries>& series, const PlotOptions& options);

/// The curvatures r = (k1, k2) of a contact model's kernels, shaded by kernel weight (Fig. 6).
Image plotContactCurvatures(const ContactModel& contact, const std::string& type_name, int width = 480,
                            int height = 400);
/// One panel per contact model of a grasp type, side by side (at most 3 per row).
Image plotTypeCurvatures(const GraspTypeModel& type);

/// A weighted principal-component projection of joint vectors (Fig. 7).
struct ConfigurationProjection {
  Eigen::VectorXd mean;
  Eigen::MatrixXd axes;       ///< D x 2: the first two principal directions
  Eigen::Vector2d variances;  ///< along them
  Eigen::Vector2d project(const Eigen::VectorXd& q) const { return axes.transpose() * (q - mean); }
};
/// The PCA of the kernels of every type's configuration model, each type weighted equally (its
/// kernel weights sum to 1). InputError if the model has no types or the dimensions differ.
ConfigurationProjection configurationProjection(const ModelFile& model);
/// Kernels of every type (coloured by type, shaded by weight), each type's demonstrated grasp
/// (ring) and, if `planned` is given, the planned grasps (crosses in their type's colour).
Image plotConfigurations(const ModelFile& model, const GraspsFile* planned, int width = 720, int height = 560);

}  // namespace poegrasp::viz
